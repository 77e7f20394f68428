#pragma once
// The sftc-sil subcommands, behind the command line (main.cpp). Each returns the exit status:
// 0 ok, 1 a run went non-finite, 2 usage or input error (message on stderr), 3 plots required
// but failed (campaign --require-plots).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sftc::sil {

inline constexpr double kDefaultTau = 1.0 / 30.0;
inline constexpr double kDefaultPeriod = 1e-3;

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
  std::optional<std::string> sensors;
  std::vector<std::string> inject;     ///< fault rules for sftc-can-proxy between plant and ECU  ///< "off" or "datasheet": replaces the scenario's [sensors]
  std::optional<std::string> bus;      ///< none: the direct in-process run; "inproc": lockstep over
                                       ///< the in-memory CAN bus through the codec
};
int run_command(const RunOptions& options);
struct Experiment;
/// The experiment a run's options describe (scenario, controller, seed, overrides); prints the
/// error and returns 2 on bad input, else 0. Shared by sftc-sil run, sftc-plant and sftc-ecu.
int resolve_experiment(const RunOptions& options, Experiment& experiment);

struct PlantCliOptions {
  std::optional<std::string> valves;  ///< none: u = 0
  bool road = true;
  double duration_s = 1.0;
  double tau_s = kDefaultTau;
  double step_s = 1e-4;
  std::string out_dir = "out/plant";
};
int plant_command(const PlantCliOptions& options);

struct CampaignOptions {
  std::string out_dir = "out/campaign";
  std::optional<int> seeds;  ///< seeds per uncertain scenario; default 50 synchronous-faults, 10 others
  unsigned jobs = 0;         ///< 0: hardware concurrency
  double tau_s = kDefaultTau;
  double period_s = kDefaultPeriod;
  /// Subsets (empty = all). nominal and passive always run: they are every run's references.
  std::vector<std::string> scenarios, controllers;
  bool quick = false;  ///< 3 seeds
  bool plots = true;
  bool require_plots = false;
};
int campaign_command(const CampaignOptions& options);

}  // namespace sftc::sil
