#pragma once
// Runs a plan's shard over worker threads: each cell's passive (and, on a road, conventional)
// reference once, each controller's run, metrics.json (and trace.csv where kept) written whole
// under its run id, and one row per run in DIR/results/shard-K-of-N.sqlite. Runs already in any
// results file of DIR are skipped (--resume), so an interrupted campaign finishes and no run is
// done twice. Assembly: every results file of one or more folders into DIR/campaign.sqlite.
#include <atomic>
#include <string>
#include <vector>

#include "campaign/plan.hpp"
#include "report/campaign_report.hpp"

namespace sftc::sil {

struct RunnerOptions {
  std::string out_dir;
  unsigned jobs = 1;
  unsigned shard_k = 1, shard_n = 1;  ///< this process runs shard K of N
  /// Set (e.g. by SIGINT) to stop after the runs in flight; the campaign stays resumable.
  const std::atomic<bool>* stop = nullptr;
  bool progress = true;  ///< a progress line on stderr when it is a terminal
};

struct RunnerOutcome {
  std::size_t in_shard = 0;  ///< runs of this shard
  std::size_t skipped = 0;   ///< already had results
  std::size_t done = 0;      ///< run now
  std::size_t missing_goal = 0;
  std::vector<std::string> errors;  ///< "ID: what" for runs that failed to run or be written
  bool interrupted = false;
  double elapsed_s = 0;
  /// Summed over workers: time inside the simulations (a pair's once) and sampling roads.
  double simulation_s = 0;
  double worker_s = 0;  ///< summed over workers: their whole time (overhead = worker/sim − 1)
};

/// The results file of shard K of N in `out_dir`.
std::string shard_results_path(const std::string& out_dir, unsigned shard_k, unsigned shard_n);
/// Every results file in `out_dir`/results.
std::vector<std::string> results_files(const std::string& out_dir);

RunnerOutcome run_plan(const Plan& plan, const RunnerOptions& options);

/// Merge the results of `dirs` into out/campaign.sqlite (and copy their runs/ into `out` when it
/// is another folder); returns its path and fills `info` (timing left empty; the planned runs
/// without a row as errors, read from plan.json one at a time).
/// Throws std::runtime_error: no plan.json, plans that differ.
std::string assemble_campaign(const std::vector<std::string>& dirs, const std::string& out,
                              CampaignInfo& info);

}  // namespace sftc::sil
