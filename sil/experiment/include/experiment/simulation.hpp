#pragma once
// The in-process run: plant and firmware core in one loop, no bus. The plant integrates at its
// RK4 step; the controller runs once per control period on y, its command held in between.
#include <cstdint>
#include <functional>
#include <vector>

#include <optional>

#include "control/controller_params.hpp"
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
};

struct RunResult {
  Trace trace;
  VehicleParams true_vehicle{};
  bool finite = true;  ///< false if the plant state left the finite numbers (run stopped there)
  /// The ride criteria, sampled every record period over the run; only for road scenarios.
  std::optional<RideResults> ride;
};

/// The vehicle the plant simulates: nominal, or drawn from the seed when the scenario is uncertain.
VehicleParams true_vehicle(const Scenario& scenario, std::uint64_t seed, double nominal_tau_s);

/// The road the plant runs on: the scenario's, at its speed over the true vehicle's wheelbase, the
/// ISO road drawn from `seed` when the scenario is road-seeded.
plant::RoadOptions run_road(const Scenario& scenario, std::uint64_t seed,
                            const VehicleParams& vehicle);

RunResult run_in_process(const RunConfig& config);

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

}  // namespace sftc::sil
