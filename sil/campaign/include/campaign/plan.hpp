#pragma once
// A campaign's runs, each with a stable id and the one `sftc-sil run` line that reproduces it
// alone; grouped in cells (one scenario, seed and sweep point: the runs that share the passive and
// conventional reference runs), and the deterministic shard of each cell.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"
#include "experiment/run_options.hpp"

namespace sftc::sil {

struct PlannedRun {
  std::string id;         ///< controller/scenario/seed-N[/key=value,...] (seed-0: deterministic)
  std::string point;      ///< "key=value,..." or empty
  std::string reproduce;  ///< `sftc-sil run ...`
  RunOptions options;     ///< what the run resolves (resolve_experiment), exactly as reproduce
  bool keep_trace = false;
  std::size_t cell = 0;
};

struct Plan {
  std::string source, seeds_text;
  double tau_s = 0, period_s = 0;
  std::vector<PlannedRun> runs;                 ///< in plan order
  std::vector<std::vector<std::size_t>> cells;  ///< run indices per cell, in plan order
  std::string fingerprint;                      ///< a hash of every id and reproduce line
};

/// Expand a spec and check every scenario × controller × sweep point resolves (before any run);
/// throws CampaignFileError naming the entry's FILE:LINE:COL.
Plan make_plan(const CampaignSpec& spec);

/// Shard K of N (1-based): the cells whose index is K-1 modulo N.
bool in_shard(std::size_t cell, unsigned shard_k, unsigned shard_n);

/// plan.json: what merge needs to check shards belong together and to report missing runs.
std::string plan_json(const Plan& plan);
/// Read plan.json back (runs carry id, point and reproduce only); throws std::runtime_error.
Plan read_plan_json(const std::string& path);
/// The same, one run at a time: the returned plan has no runs, `each` gets them in plan order.
Plan read_plan_json(const std::string& path, const std::function<void(const PlannedRun&)>& each);

}  // namespace sftc::sil
