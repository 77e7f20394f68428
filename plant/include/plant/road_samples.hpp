#pragma once
// The road at the stage times of the plant's RK4 steps, evaluated once and read by every plant
// that drives the same road with the same step: a run and its passive and conventional references,
// the controllers of a campaign cell. Step n evaluates the road at n·h + h/2 and n·h + h (its start
// is the last step's end); the samples are those calls on the same arguments, so a plant reading
// them is bit-identical to one evaluating its own road. Why: the road's sines are a third of a
// paper-road run's CPU.
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "plant/road.hpp"

namespace sftc::plant {

class RoadSamples {
 public:
  /// Steps kept at most (64 bytes each, 16 MiB): a plant evaluates later steps itself, so the
  /// memory stays bounded however long the run.
  static constexpr std::int64_t kMaxSteps = std::int64_t{1} << 18;

  /// No steps sampled (a plant on it evaluates its road itself); assign() fills it.
  RoadSamples();
  /// The road of `options` sampled for min(steps, kMaxSteps) RK4 steps of `step_s`.
  /// std::invalid_argument for a bad road or step.
  RoadSamples(const RoadOptions& options, double step_s, std::int64_t steps);
  /// The same for another road, in the memory of the last (a campaign worker's cell after cell:
  /// no fresh pages to fault in). No plant may be reading these samples meanwhile.
  void assign(const RoadOptions& options, double step_s, std::int64_t steps);

  const Road& road() const { return road_; }
  double step_s() const { return step_s_; }
  /// Steps sampled: half() and end() take n < steps().
  std::int64_t steps() const { return steps_; }
  /// Heights at n·h + h/2 and at n·h + h.
  Eigen::Map<const Eigen::Vector4d> half(std::int64_t n) const {
    return Eigen::Map<const Eigen::Vector4d>(heights_.get() + 8 * n);
  }
  Eigen::Map<const Eigen::Vector4d> end(std::int64_t n) const {
    return Eigen::Map<const Eigen::Vector4d>(heights_.get() + 8 * n + 4);
  }

 private:
  struct Free {
    void operator()(double* p) const;
  };
  Road road_;
  double step_s_ = 0.0;
  std::int64_t steps_ = 0, capacity_ = 0;
  /// Per step the 4 heights at n·h + h/2, then the 4 at n·h + h. In huge pages where the kernel
  /// gives them: a fresh 4 KiB page costs a fault each (1 600 for a 10 s run, as much CPU as the
  /// sines they save on this machine), a 2 MiB page one fault per 32 768 steps.
  std::unique_ptr<double[], Free> heights_;
};

}  // namespace sftc::plant
