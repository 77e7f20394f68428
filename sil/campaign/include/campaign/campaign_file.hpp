#pragma once
// What a campaign is: scenarios × controllers × seeds × sweep points, from a campaign file (TOML,
// README "Campaigns") or from sftc-sil campaign's shorthand flags. Every error names the file and
// the line.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sftc::sil {

/// A campaign file that cannot be used; what() is "FILE:LINE:COL: message".
class CampaignFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One scenario of the campaign with the controllers and seeds it runs.
struct CampaignScenario {
  std::string ref;  ///< a built-in name, or a scenario file's path (resolved against the campaign)
  std::vector<std::string> controllers;
  std::vector<std::uint64_t> seeds;  ///< used only if the scenario is seeded
  std::string where;                 ///< "FILE:LINE:COL" of its entry, for messages
};

/// One key of the [sweep] table: a controller parameter (any --set key) and its values.
struct SweepKey {
  std::string key;
  std::vector<std::string> values;  ///< as --set takes them
  std::vector<std::string> where;   ///< "FILE:LINE:COL" of each value
};

struct CampaignSpec {
  std::string source;  ///< "FILE" or "flags ..." (the report's header)
  std::vector<CampaignScenario> scenarios;
  std::string seeds_text;  ///< for the report, e.g. "41..1040"
  double tau_s = 0, period_s = 0;
  std::optional<double> duration_s;  ///< overrides every scenario's
  std::vector<SweepKey> sweep;       ///< the grid is their product, in file order
  /// Run ids (shell globs, `*` across '/') whose trace.csv is kept; metrics of every run are.
  std::vector<std::string> keep_traces;
  std::string where_sweep;  ///< "FILE:LINE:COL" of [sweep]
};

/// Parse and check a campaign file (keys, ranges, that each scenario is a built-in name or a
/// scenario file that parses); throws CampaignFileError.
CampaignSpec load_campaign_file(const std::string& path);
/// Same, from text (`source_name` in messages, `base_dir` for relative scenario paths).
CampaignSpec parse_campaign_text(const std::string& text, const std::string& source_name,
                                 const std::string& base_dir);

/// "A..B" (inclusive, A <= B) → A, A+1, ..., B; throws std::invalid_argument otherwise.
std::vector<std::uint64_t> parse_seed_range(const std::string& text);

/// Every top-level key and table of a campaign file, for --help.
std::string campaign_file_keys_help();

}  // namespace sftc::sil
