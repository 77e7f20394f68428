#pragma once
// The road at the stage times of the plant's RK4 steps, evaluated once and read by every plant
// that drives the same road with the same step: a run and its passive and conventional references,
// the controllers of a campaign cell. Step n evaluates the road at n·h + h/2 and n·h + h (its start
// is the last step's end); the samples are those calls on the same arguments, so a plant reading
// them is bit-identical to one evaluating its own road. Why: the road's sines are a third of a
// paper-road run's CPU. Filled at once (assign: a campaign cell's runs, one after the other), or
// by the plants themselves as they drive (start: a run and its references on their own threads):
// a plant reads a step another has put there, else evaluates it and puts it there.
#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <memory>

#include "plant/road.hpp"

namespace sftc::plant {

class RoadSamples {
 public:
  /// Steps kept at most (64 bytes each, 16 MiB): a plant evaluates later steps itself, so the
  /// memory stays bounded however long the run.
  static constexpr std::int64_t kMaxSteps = std::int64_t{1} << 18;

  /// No room (a plant on it evaluates its road itself); assign() or start() make it.
  RoadSamples();
  /// The road of `options` sampled for min(steps, kMaxSteps) RK4 steps of `step_s`.
  /// std::invalid_argument for a bad road or step.
  RoadSamples(const RoadOptions& options, double step_s, std::int64_t steps);
  /// The same for another road, in the memory of the last (a campaign worker's cell after cell:
  /// no fresh pages to fault in). No plant may be reading these samples meanwhile. When the last
  /// assign was this road, step and length, its heights are kept, and when it differed only in
  /// the rear delay, its front axle's: a campaign's cells differ by vehicle, mostly not by road.
  /// Returns whether it evaluated any height.
  bool assign(const RoadOptions& options, double step_s, std::int64_t steps);
  /// Room for min(steps, kMaxSteps) steps of `options`' road, none sampled: the plants driving it
  /// fill it (put). In the memory of the last; no plant may be on these samples meanwhile.
  void start(const RoadOptions& options, double step_s, std::int64_t steps);

  const Road& road() const { return road_; }
  double step_s() const { return step_s_; }
  /// Steps with room: get() and put() take n < steps().
  std::int64_t steps() const { return steps_; }
  /// Step n's heights at n·h + h/2 and n·h + h, if a plant (or assign) has put them here.
  /// Safe while plants on other threads put theirs.
  bool get(std::int64_t n, Eigen::Vector4d& half_m, Eigen::Vector4d& end_m) const;
  /// Step n's heights as a plant evaluated them: kept unless another plant holds step n already
  /// (the same values: the same calls on the same arguments).
  void put(std::int64_t n, const Eigen::Vector4d& half_m, const Eigen::Vector4d& end_m);

 private:
  struct Free {
    void operator()(double* p) const;
  };
  Road road_;
  double step_s_ = 0.0;
  std::int64_t steps_ = 0, capacity_ = 0;
  /// Every step is kReady, put there by assign (start() clears it: plants fill those later).
  bool assigned_ = false;
  /// Per step: kEmpty, kWriting (a plant claimed it and writes its heights) or kReady.
  std::unique_ptr<std::atomic<std::uint8_t>[]> state_;
  /// Per step the 4 heights at n·h + h/2, then the 4 at n·h + h. In huge pages where the kernel
  /// gives them: a fresh 4 KiB page costs a fault each (1 600 for a 10 s run, as much CPU as the
  /// sines they save on this machine), a 2 MiB page one fault per 32 768 steps.
  std::unique_ptr<double[], Free> heights_;
};

}  // namespace sftc::plant
