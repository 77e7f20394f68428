#pragma once
// The in-process run: plant and firmware core in one loop, no bus. The plant integrates at its
// RK4 step; the controller runs once per control period on y, its command held in between.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include <optional>

#include "control/controller.hpp"
#include "control/controller_params.hpp"
#include "experiment/metrics.hpp"
#include "experiment/ride_criteria.hpp"
#include "experiment/scenario.hpp"
#include "experiment/trace.hpp"

namespace sftc::sil {

struct RunConfig {
  Scenario scenario{};
  fw::ControllerParams controller{};
  std::uint64_t seed = 1;
  double record_period_s = 1e-3;  ///< trace row spacing
  /// When set, run_loop hands each trace row here as it makes it and keeps none (constant
  /// memory: a writer that streams the trace while the run goes); RunResult::trace stays empty.
  std::function<void(const TraceRow&)> on_row;
  /// The road sampled once for the runs that drive it (sample_road, or start_road_samples and
  /// filled by the runs themselves as they go, on their own threads): the same heights, computed
  /// once. Used when it is this run's road at its plant step; else (or null) the plant evaluates
  /// its road itself. Either way the same trace, bit for bit.
  std::shared_ptr<plant::RoadSamples> road_samples;
  /// When set and true, the run stops at its next control period (the rows so far are its
  /// result): a reference on its own thread whose run was interrupted is not waited for.
  const std::atomic<bool>* cancel = nullptr;
};

struct RunResult {
  Trace trace;        ///< every row, unless RunConfig::on_row took them (or a PlantLoop made them)
  Metrics metrics{};  ///< over every row, computed online as the rows are made
  std::size_t rows = 0;  ///< trace rows made
  VehicleParams true_vehicle{};
  bool finite = true;  ///< false if the plant state left the finite numbers (run stopped there)
  /// The ride criteria, sampled every record period over the run; only for road scenarios.
  std::optional<RideResults> ride;
  /// Against the nominal reference, when computed as the run went (NominalComparison); else
  /// make_record computes it from the two traces.
  std::optional<Recovery> recovery;
};

/// The vehicle the plant simulates: nominal, or drawn from the seed when the scenario is uncertain.
VehicleParams true_vehicle(const Scenario& scenario, std::uint64_t seed, double nominal_tau_s);

/// The road the plant runs on: the scenario's, at its speed over the true vehicle's wheelbase, the
/// ISO road drawn from `seed` when the scenario is road-seeded.
plant::RoadOptions run_road(const Scenario& scenario, std::uint64_t seed,
                            const VehicleParams& vehicle);

RunResult run_in_process(const RunConfig& config);
/// Two runs at once, each result the same bits as its run_in_process: their plants step side by
/// side (plant::step_side_by_side), so a core does more runs a second. Throws where either
/// run's set-up does (before either has stepped).
std::pair<RunResult, RunResult> run_in_process_side_by_side(const RunConfig& a, const RunConfig& b);

/// config's road sampled at its plant step for its duration into `samples`, in their memory (no
/// plant may be reading them meanwhile), for RunConfig::road_samples of every run on the same
/// road: the same scenario, seed and vehicle (a campaign cell's runs).
void sample_road(const RunConfig& config, plant::RoadSamples& samples);
/// `samples` made ready for config's road at its plant step for its duration, none sampled yet:
/// the runs on them fill them as they go (RoadSamples::start).
void start_road_samples(const RunConfig& config, plant::RoadSamples& samples);

/// What the controller side returns each control period (the trace records it).
struct ControlSample {
  Eigen::Vector4d spool_cmd_m = Eigen::Vector4d::Zero();
  Eigen::Vector4d pressure_ref_pa = Eigen::Vector4d::Zero();  ///< NaN where not observable
  Eigen::Vector4d rho_hat = Eigen::Vector4d::Ones();
  plant::BypassState bypass_open{};  ///< bypass valve commands (a plant without them ignores them)
};
/// y(t_k) and t_k [us] in, this period's command out; called once per control period.
using ControlFn =
    std::function<void(const plant::Outputs& y, std::uint64_t t_us, ControlSample& out)>;

/// One trace row of the plant at t_s with the command applied (spool_cmd_m, before ρ).
TraceRow trace_row(double t_s, const plant::Plant& plant, const Eigen::Vector4d& spool_cmd_m,
                   const Eigen::Vector4d& rho, const ControlSample& control);

/// The plant loop with any controller side: in process (run_in_process), or over a bus.
RunResult run_loop(const RunConfig& config, const ControlFn& control);

/// run_loop one trace row at a time, keeping none (constant memory): run_loop drives one, and
/// two can go side by side (a run and its nominal reference for the recovery times).
/// RunConfig::on_row is not called; the caller has each row from next().
class PlantLoop {
 public:
  /// `config` and `control` must outlive the loop.
  PlantLoop(const RunConfig& config, const ControlFn& control);
  /// The next trace row; false at the end or where the state left the finite numbers.
  bool next(TraceRow& row);
  /// What the rows so far give (RunResult::trace empty); whole once next() returned false.
  RunResult result() const;

  // next()'s pieces, for loops driven side by side (run_in_process_side_by_side): per step,
  // begin_step, then (if ready_to_step) the plant's step of applied_input() and end_step.
  /// The control at its period, ρ, and the trace row at its period (true: `row` is made).
  bool begin_step(TraceRow& row);
  /// False once the run is over (its end, a non-finite state or a cancel).
  bool ready_to_step();
  Eigen::Vector4d applied_input() const { return rho_.cwiseProduct(out_.spool_cmd_m); }
  bool end_step();     ///< after the plant stepped: false where the state left the finite numbers
  bool finish_step();  ///< ready_to_step, the plant's step, end_step: false at the end
  bool done() const { return done_; }
  plant::Plant& plant() { return plant_; }

 private:
  const RunConfig& config_;
  const ControlFn& control_;
  RunResult result_;
  plant::Plant plant_;
  double h_s_;
  std::int64_t per_control_, per_record_, total_;
  std::optional<RideCriteria> ride_;
  bool sensed_;
  plant::SensorModel sensors_;
  ControlSample out_;
  Eigen::Vector4d rho_ = Eigen::Vector4d::Ones();
  MetricsAccumulator metrics_;
  std::int64_t n_ = 0;
  std::int64_t next_control_n_ = 0, next_record_n_ = 0;  ///< the next steps that control, record
  bool row_pending_step_ = false;  ///< next() returned the row of step n_, not yet stepped
  bool done_ = false;
};

}  // namespace sftc::sil

namespace sftc::sil {

/// run_in_process's loop (the firmware core in process) one row at a time, keeping none.
class InProcessLoop {
 public:
  /// `config` must outlive the loop.
  explicit InProcessLoop(const RunConfig& config);
  InProcessLoop(const InProcessLoop&) = delete;
  InProcessLoop& operator=(const InProcessLoop&) = delete;
  bool next(TraceRow& row) { return loop_.next(row); }
  RunResult result() const { return loop_.result(); }
  PlantLoop& plant_loop() { return loop_; }

 private:
  fw::Controller controller_;
  ControlFn control_;
  PlantLoop loop_;
};

}  // namespace sftc::sil
