#pragma once
// A campaign's runs, each with a stable id and the one `sftc-sil run` line that reproduces it
// alone; grouped in cells (one scenario, seed and sweep point: the runs that share the passive and
// conventional reference runs), and the deterministic shard of each cell.
#include <cstdint>
#include <functional>
#include <ostream>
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

/// The runs in plan order (sweep point, scenario, seed, controller), made one at a time from the
/// spec on demand: a plan's memory does not grow with its runs. A cell's runs are consecutive.
struct Plan {
  std::string source, seeds_text;
  double tau_s = 0, period_s = 0;
  std::string fingerprint;  ///< a hash of every id and reproduce line

  std::size_t size() const { return runs_; }
  std::size_t cell_count() const { return cells_; }
  /// Cell `c`'s runs: indices first .. first + count - 1.
  std::pair<std::size_t, std::size_t> cell(std::size_t c) const;
  /// Run `i` (0 <= i < size()).
  PlannedRun run(std::size_t i) const;

 private:
  friend Plan make_plan(const CampaignSpec& spec);
  /// One scenario at one sweep point: its seeds × controllers runs, one cell per seed.
  struct Block {
    std::size_t first_run = 0, first_cell = 0, point = 0, scenario = 0;
  };
  CampaignSpec spec_;
  std::vector<bool> seeded_;
  std::vector<std::string> names_;  ///< the scenarios' names (ids)
  std::vector<std::vector<std::pair<std::string, std::string>>> points_;
  std::vector<std::string> labels_;  ///< "key=value,..." per point
  std::vector<Block> blocks_;        ///< the non-empty ones, in plan order
  std::size_t runs_ = 0, cells_ = 0;
  std::size_t seeds_of(std::size_t scenario) const;
  const Block& block_of_run(std::size_t i) const;
};

/// Expand a spec and check every scenario × controller × sweep point resolves (before any run);
/// throws CampaignFileError naming the entry's FILE:LINE:COL.
Plan make_plan(const CampaignSpec& spec);

/// Shard K of N (1-based): the cells whose index is K-1 modulo N.
bool in_shard(std::size_t cell, unsigned shard_k, unsigned shard_n);

/// plan.json (one run per line): what merge needs to check shards belong together and to report
/// missing runs.
void write_plan_json(std::ostream& os, const Plan& plan);
/// Read plan.json back: its head (fingerprint, source, seeds, τ, period; size() is 0), and each
/// run (id, point, reproduce, cell) to `each` in plan order, one at a time; throws
/// std::runtime_error.
Plan read_plan_json(const std::string& path,
                    const std::function<void(const PlannedRun&)>& each = {});

}  // namespace sftc::sil
