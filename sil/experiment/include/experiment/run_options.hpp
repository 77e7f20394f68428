#pragma once
// What a run is asked for on a command line (scenario, controller, seed, τ, period, overrides,
// bus), and the experiment it resolves to.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment/experiment.hpp"
#include "vehicle/vehicle_params.hpp"

namespace sftc::sil {

inline constexpr double kDefaultTau = kDefaultSpoolTau_s;
inline constexpr double kDefaultPeriod = 1e-3;
/// What a run can hold (the trace is kept in memory) and the firmware's float time base take.
inline constexpr double kMaxDuration_s = 600.0;
inline constexpr double kMinPeriod_s = 1e-5;
inline constexpr double kMaxPeriod_s = 0.1;
inline constexpr double kMinPlantStep_s = 1e-7;

struct RunOptions {
  std::string scenario;                   ///< built-in name or TOML file
  std::optional<std::string> controller;  ///< else the scenario file's
  std::optional<std::uint64_t> seed;      ///< else the file's, else 1
  std::optional<double> duration_s;
  double tau_s = kDefaultTau;
  double period_s = kDefaultPeriod;
  std::optional<std::string> out_dir;  ///< default out/run/<scenario>-<controller>
  std::vector<std::string> sets;       ///< key=value
  std::string mode = "lockstep";       ///< or "realtime" (bus processes on the wall clock)
  std::optional<std::string> sensors;  ///< "off" or "datasheet": replaces the scenario's [sensors]
  std::optional<std::string> road;  ///< --road SPEC: replaces the scenario's road (parse_road_spec)
  std::optional<std::string> bypass;  ///< --bypass on|off: replaces the scenario's plant.bypass
  std::vector<std::string> inject;    ///< fault rules for sftc-can-proxy between plant and ECU
  std::string trace_format = "csv";   ///< or "binary": DIR/trace.bin (trace.hpp) for sftc-sil run
  std::optional<std::string> bus;     ///< none: the direct in-process run; "inproc": lockstep over
                                      ///< the in-memory CAN bus through the codec
};

/// Bad input in what a user asked for (an option, a scenario, a parameter).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The experiment a run's options describe (scenario, controller, seed, overrides). Throws
/// UsageError or ScenarioFileError on bad input. Shared by sftc-sil run, sftc-plant, sftc-ecu and
/// sftc-replay.
Experiment resolve_experiment(const RunOptions& options);
/// The limits resolve_experiment enforces, one line for --help.
std::string run_limits_help();

}  // namespace sftc::sil
