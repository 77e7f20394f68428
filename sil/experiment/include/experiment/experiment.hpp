#pragma once
// One experiment of the runner and the campaign: a scenario, a controller set-up and a seed, with
// the reference runs its metrics need (README "Metrics"):
//   passive  the passive car on the same scenario and seed (RMS ratios, the recovery band);
//   nominal  the same controller on the fault-free, nominal-parameter version of the scenario
//            (y_nominal of the recovery time); only for scenarios with faults.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "control/controller_params.hpp"
#include "experiment/metrics.hpp"
#include "experiment/scenario.hpp"
#include "experiment/simulation.hpp"

namespace sftc::sil {

/// key=value overrides for set_controller_param, applied in order.
using ParamOverrides = std::vector<std::pair<std::string, std::string>>;

struct Experiment {
  Scenario scenario{};
  std::string controller = "apid-smc";  ///< a controller_variant name
  fw::ControllerParams params{};  ///< what the controller runs with (see make_controller_params)
  std::uint64_t seed = 1;         ///< used only if scenario.uncertain
  double tau_s = 1.0 / 30.0;      ///< nominal spool time constant (plant nominal and controller)
  double period_s = 1e-3;         ///< control period, as requested (params.period_s is a Real)
};

/// Variant defaults at `tau_s`, the control period, then `overrides` in order ("period" among them
/// also updates `period_s`). Throws std::invalid_argument naming the key and the expected form.
fw::ControllerParams make_controller_params(const std::string& variant, double tau_s,
                                            double& period_s, const ParamOverrides& overrides);
/// Build a complete experiment (same rules as make_controller_params).
Experiment make_experiment(const Scenario& scenario, const std::string& variant, std::uint64_t seed,
                           double tau_s, double period_s, const ParamOverrides& overrides);

/// The fault-free, nominal-parameter version of a scenario: same road, plant options and duration.
Scenario nominal_reference(const Scenario& scenario);

RunConfig run_config(const Experiment& e);
RunConfig passive_config(const Experiment& e);  ///< same scenario and seed, passive controller
RunConfig nominal_config(const Experiment& e);  ///< same controller on nominal_reference(scenario)
/// Same scenario and seed, the car with its actuators removed (the ride criteria's reference).
RunConfig conventional_config(const Experiment& e);

/// The ride criteria of the two reference cars on the same road, seed and vehicle.
struct RideReferences {
  std::optional<RideResults> locked;        ///< passive (u ≡ 0, locked struts)
  std::optional<RideResults> conventional;  ///< actuators removed
};

/// Everything metrics.json and the summary report about one run.
struct RunRecord {
  std::string scenario;
  std::string controller;
  std::optional<std::uint64_t> seed;  ///< empty for deterministic scenarios
  double tau_s = 0, period_s = 0, duration_s = 0;
  bool finite = true;
  Metrics metrics{};
  Metrics passive{};
  std::optional<Recovery> recovery;  ///< only for scenarios with faults
  fw::ControllerParams params{};
  std::optional<RideResults> ride;  ///< road scenarios only (is_road_scenario)
  std::optional<RideResults> ride_locked;
  std::optional<RideResults> ride_conventional;
};

/// The recovery times of a run whose rows come one at a time (in process, or read back from the
/// plant's trace.csv), against the nominal reference run in process beside it: each run row is
/// paired with the nominal row of the same step, in constant memory.
class NominalComparison {
 public:
  /// `passive`: the passive reference's metrics (the band); the nominal run is nominal_config(e).
  NominalComparison(const Experiment& e, const Metrics& passive);
  void add(const TraceRow& run_row);
  /// After the run's last row: the nominal run to its end, then the recovery (never recovered
  /// unless both runs are finite and equally long, as make_record says).
  Recovery finish(bool run_finite);
  /// The nominal run's result (its trace empty); whole after finish().
  RunResult nominal() const { return loop_.result(); }

 private:
  RunConfig config_;
  InProcessLoop loop_;
  RecoveryAccumulator recovery_;
  std::size_t run_rows_ = 0, nominal_rows_ = 0;
  bool nominal_ended_ = false;
};

/// Fold a run and its references into a record. Uses run.metrics, and run.recovery when set.
/// `nominal` is needed only if the scenario has faults and run.recovery is not set; a non-finite
/// run or reference (traces of unequal length) gives "never recovered".
RunRecord make_record(const Experiment& e, const RunResult& run, const Metrics& passive,
                      const RunResult* nominal, const RideReferences& ride_refs = {});

}  // namespace sftc::sil
