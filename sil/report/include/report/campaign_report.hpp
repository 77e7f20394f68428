#pragma once
// The campaign's report.md: the goals per run and their statistics, every failing run with the
// command that reproduces it, a metrics table per scenario over controllers (and seeds), the plots.
// It is made from the rows of campaign.sqlite (campaign/result_store.hpp), so a merged campaign
// and a one-machine campaign give the same report; it reads them through CampaignRows, streamed
// and ordered by the database, so its memory does not grow with the number of runs.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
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

/// The corners whose effectiveness ρ fell below 1 in any row, a row at a time (a streamed run)
/// or over a kept trace.
class FaultedCorners {
 public:
  void add(const TraceRow& row) {
    for (std::size_t j = 0; j < 4; ++j) faulted_[j] = faulted_[j] || row.rho[j] < 1.0;
  }
  void add(const Trace& trace) {
    for (const TraceRow& row : trace) add(row);
  }
  int count() const {
    int n = 0;
    for (bool f : faulted_) n += f ? 1 : 0;
    return n;
  }

 private:
  std::array<bool, 4> faulted_{};
};

/// A run's row from its record and its count of faulted corners (FaultedCorners).
CampaignRun campaign_run(const RunRecord& record, int fault_corners, std::string id,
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
/// The same of n sorted values given by `at(i)` (called for the order statistics it needs only).
double quantile_of(std::size_t n, double q, const std::function<double(std::size_t)>& at);

/// One group of the report: one controller at one sweep point on one scenario, every seed.
struct CampaignGroup {
  std::string scenario, controller, point;
  std::size_t runs = 0, finite = 0;
  std::uint64_t last_seed = 0;  ///< the highest seed (0: deterministic)
  CampaignRun first;            ///< its first run (lowest seed, then plan order), criteria not read
};

/// A per-run value the report orders over a group's runs.
struct RunValue {
  enum class Kind { kRmsRatio, kRecovery, kPassiveRms, kRide, kRideRatio };
  Kind kind = Kind::kRmsRatio;
  std::size_t axis = 0;   ///< metric_axes() index (RMS ratio, passive RMS), 0..2 (recovery)
  std::string criterion;  ///< a ride criterion (kRide: its value; kRideRatio: / the conventional's)
};

/// What the report reads of a campaign (campaign.sqlite: campaign/result_store.hpp), one run or one
/// value at a time. Runs come without their criteria (the report orders those through each_sorted).
class CampaignRows {
 public:
  virtual ~CampaignRows() = default;
  virtual std::size_t count() = 0;
  /// Every group, in plan order of its first run.
  virtual std::vector<CampaignGroup> groups() = 0;
  /// Every run, in plan order.
  virtual void each_run(const std::function<void(const CampaignRun&)>& f) = 0;
  /// The runs of `g` in group order (seed, then plan order).
  virtual void each_run(const CampaignGroup& g,
                        const std::function<void(const CampaignRun&)>& f) = 0;
  /// `v` of each run of `g` (the finite ones if `finite_only`), ascending with NaN last and ties in
  /// group order, with the run's id. "never" recovered is +inf; a ratio to 0 is ±inf (0/0 NaN).
  virtual void each_sorted(const CampaignGroup& g, const RunValue& v, bool finite_only,
                           const std::function<void(double, const std::string&)>& f) = 0;
};

/// Markdown for `rows` to `os`; scenarios in built-in order, then the others in plan order,
/// controllers in controller_variant order, sweep points in plan order.
void write_campaign_report(std::ostream& os, CampaignRows& rows, const CampaignInfo& info,
                           const PlotOutcome& plots);

}  // namespace sftc::sil
