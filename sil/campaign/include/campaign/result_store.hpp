#pragma once
// campaign.sqlite (README "Campaigns": tables runs and criteria). Each worker process writes its
// own file (results/shard-K-of-N.sqlite; one transaction per run, so a killed worker leaves whole
// runs only); merge_results() unites them into one campaign.sqlite, which the report reads through
// the CampaignRows queries (one row at a time, ordered by SQLite: memory flat in the runs).
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "report/campaign_report.hpp"

struct sqlite3;

namespace sftc::sil {

class ResultStore : public CampaignRows {
 public:
  /// Open (create with the schema if new) `path`; throws std::runtime_error naming it. A worker's
  /// own file is held `exclusive` (WAL without shared memory, safe on a network filesystem).
  explicit ResultStore(const std::string& path, bool exclusive = false);
  ~ResultStore() override;
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// Store one run and its criteria in one transaction (thread-safe). `ord`: its plan position.
  void insert(const CampaignRun& run, std::size_t ord);
  /// The ids of the runs stored.
  std::set<std::string> ids();
  /// Whether run `id` has a row.
  bool has(const std::string& id);

  // CampaignRows (the report's reads).
  std::size_t count() override;
  std::vector<CampaignGroup> groups() override;
  void each_run(const std::function<void(const CampaignRun&)>& f) override;
  void each_run(const CampaignGroup& g, const std::function<void(const CampaignRun&)>& f) override;
  void each_sorted(const CampaignGroup& g, const RunValue& v, bool finite_only,
                   const std::function<void(double, const std::string&)>& f) override;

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
