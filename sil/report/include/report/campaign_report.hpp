#pragma once
// The campaign's report.md: the goals per run and their statistics, every failing run with the
// command that reproduces it, a metrics table per scenario over controllers (and seeds), the plots.
// It is made from the rows of campaign.sqlite (campaign/result_store.hpp), so a merged campaign
// and a one-machine campaign give the same report.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiment/experiment.hpp"

namespace sftc::sil {

struct PlotOutcome {
  bool ok = false;
  std::string message;               ///< why not, when !ok
  std::vector<std::string> figures;  ///< paths relative to the campaign folder
};

/// What the report says about the campaign as a whole. Everything but `timing` is the same for a
/// campaign run on one machine and the same campaign run in shards and merged.
struct CampaignInfo {
  double tau_s = 0, period_s = 0;
  std::string seeds;                ///< e.g. "1..10 (synchronous-faults 1..50)"
  std::string source;               ///< the campaign file, or the shorthand flags
  std::size_t planned = 0;          ///< runs in the plan
  std::vector<std::string> errors;  ///< runs that could not be done or written, missing runs
  std::string timing;               ///< one line: threads, shards, wall time (may differ)
};

using FlatCriteria = std::vector<std::pair<std::string, double>>;

/// One run of a campaign as its results store holds it (README "Campaigns": the runs and criteria
/// tables).
struct CampaignRun {
  std::string id;         ///< controller/scenario/seed-N[/key=value,...]
  std::string point;      ///< the sweep point "key=value,key=value", empty without a sweep
  std::string reproduce;  ///< the `sftc-sil run ...` line that gives this run alone
  std::string scenario, controller;
  std::optional<std::uint64_t> seed;  ///< empty for deterministic scenarios
  double tau_s = 0, period_s = 0, duration_s = 0;
  bool finite = true;
  int fault_corners = 0;  ///< corners whose effectiveness fell below 1 during the run
  Metrics metrics{}, passive{};
  std::optional<Recovery> recovery;  ///< only for scenarios with faults
  std::optional<FlatCriteria> ride, ride_conventional, ride_locked;  ///< road scenarios only
};

/// A run's row from its record: `trace` gives the faulted corners.
CampaignRun campaign_run(const RunRecord& record, const Trace& trace, std::string id,
                         std::string point, std::string reproduce);

/// One per-run goal (README "Campaigns"): whether it applies to a run, whether the run meets it,
/// and by how much it misses (> 0 a miss; the worst runs are those with the largest excess).
struct GoalCheck {
  std::string goal;
  bool pass = true;
  double excess = 0;  ///< the largest (value − limit), or +inf for a non-finite run
};
/// The goals that apply to `run`, each checked.
std::vector<GoalCheck> run_goals(const CampaignRun& run);
/// The names of every per-run goal, in report order.
const std::vector<std::string>& run_goal_names();

/// Wilson score interval's lower bound for k successes of n at 95 % (z = 1.96); 0 for n = 0.
double wilson_lower_bound(std::size_t k, std::size_t n);
/// The q-quantile (0..1) of `sorted` with linear interpolation between order statistics
/// (Hyndman & Fan type 7, numpy's default); NaN if empty.
double quantile_sorted(const std::vector<double>& sorted, double q);

/// Markdown for `runs`, given in plan order; scenarios in built-in order, then the others in plan
/// order, controllers in controller_variant order, sweep points in plan order.
std::string campaign_report_markdown(const std::vector<CampaignRun>& runs, const CampaignInfo& info,
                                     const PlotOutcome& plots);

}  // namespace sftc::sil
