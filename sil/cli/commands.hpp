#pragma once
// The sftc-sil subcommands, behind the command line (main.cpp). Each returns the exit status:
// 0 ok, 1 a run went non-finite, 2 usage or input error (message on stderr), 3 plots required
// but failed (campaign --require-plots).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "experiment/run_options.hpp"

namespace sftc::sil {

int run_command(const RunOptions& options);
/// resolve_experiment for a command: prints the error and returns 2 on bad input, else 0.
int resolve_experiment_or_report(const RunOptions& options, Experiment& experiment);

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
  std::optional<std::string> file;  ///< a campaign file (README "Campaigns"); else the flags below
  std::string out_dir = "out/campaign";
  std::optional<int>
      seeds;          ///< seeds per uncertain scenario; default 50 synchronous-faults, 10 others
  unsigned jobs = 0;  ///< 0: hardware concurrency
  double tau_s = kDefaultTau;
  double period_s = kDefaultPeriod;
  /// Subsets (empty = all). nominal and passive always run: they are every run's references.
  std::vector<std::string> scenarios, controllers;
  bool quick = false;  ///< 3 seeds
  bool roads = false;  ///< also every built-in road scenario
  bool plots = true;
  bool require_plots = false;
  bool no_traces = false;  ///< keep no trace.csv, whatever the shorthand or [keep] asks for
  unsigned shard_k = 1, shard_n = 1;  ///< --shard K/N
  bool resume = false;
  bool progress = true;
  // --slurm: one array task per shard, submitted, waited for, merged (campaign_slurm.cpp).
  bool slurm = false, emit_only = false;
  std::optional<std::string> partition, time_limit;
  unsigned tasks = 0;  ///< array tasks (shards); 0: one per ~60 s of runs, at most the runs' cells
  std::vector<std::string> argv;  ///< how this campaign was asked for (for the array's tasks)
};
int campaign_command(const CampaignOptions& options);

struct CampaignMergeOptions {
  std::vector<std::string> dirs;
  std::string out_dir;
  bool plots = true;
  bool require_plots = false;
};
int campaign_merge_command(const CampaignMergeOptions& options);

}  // namespace sftc::sil
