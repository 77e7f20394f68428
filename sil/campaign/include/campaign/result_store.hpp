#pragma once
// campaign.sqlite (README "Campaigns": tables runs and criteria). Each worker process writes its
// own file (results/shard-K-of-N.sqlite; one transaction per run, so a killed worker leaves whole
// runs only); merge_results() unites them into one campaign.sqlite, which the report reads.
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "report/campaign_report.hpp"

struct sqlite3;

namespace sftc::sil {

class ResultStore {
 public:
  /// Open (create with the schema if new) `path`; throws std::runtime_error naming it. A worker's
  /// own file is held `exclusive` (WAL without shared memory, safe on a network filesystem).
  explicit ResultStore(const std::string& path, bool exclusive = false);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// Store one run and its criteria in one transaction (thread-safe). `ord`: its plan position.
  void insert(const CampaignRun& run, std::size_t ord);
  /// The ids of the runs stored.
  std::set<std::string> ids();
  /// Every run, in plan order.
  std::vector<CampaignRun> load();

 private:
  void exec(const char* sql);
  std::string path_;
  sqlite3* db_ = nullptr;
  std::mutex mutex_;
};

/// Unite the runs of `inputs` (result files) into a fresh `out` (written as out.partial, then
/// renamed); a run in several inputs is taken once. Throws std::runtime_error.
void merge_results(const std::vector<std::string>& inputs, const std::string& out);

}  // namespace sftc::sil
