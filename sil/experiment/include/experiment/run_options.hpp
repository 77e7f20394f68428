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
inline constexpr double kMinPeriod_s = 1e-5;
/// The lockstep ECU counts control periods in the 32-bit SYNC_StepCounter: a run holds at most
/// 2^32 - 1 periods, at the shortest period (2^32 - 1)·kMinPeriod_s = 42 949.67 s (11.9 h). The
/// other counters and times do not bind below it: the plant's step index (int64, exact in the
/// double t = n·h to 2^53 steps: 9e8 s at the smallest step), the firmware's time (uint64 µs), the
/// trace rows (size_t). No run keeps its trace in memory (issue 12); trace.csv takes ~0.74 MB per
/// simulated second at the default 1 kHz rows.
inline constexpr double kMaxSyncSteps = 4294967295.0;
inline constexpr double kMaxDuration_s = kMaxSyncSteps * kMinPeriod_s;
/// What still keeps a whole trace in memory: the real-time plant (sil/bus/src/realtime_loops.cpp)
/// and the campaign runner's runs (sil/campaign); 600 s of rows is ~220 MB.
inline constexpr double kMaxKeptTraceDuration_s = 600.0;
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
