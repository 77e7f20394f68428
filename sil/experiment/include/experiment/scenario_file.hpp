#pragma once
// User scenarios in TOML (README "Scenario files"): road, faults, uncertainty, plant options,
// controller and gain overrides. Every error names the file, the key and the expected form.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "experiment/scenario.hpp"

namespace sftc::sil {

/// A scenario file that cannot be used; what() is "FILE[:LINE:COL]: message".
class ScenarioFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScenarioFile {
  Scenario scenario;                      ///< name defaults to the file's stem
  std::optional<std::uint64_t> seed;      ///< [uncertainty] seed
  std::optional<std::string> controller;  ///< a controller_variant name the file pins
  /// [gains] as set_controller_param key/value pairs, in file order; checked against the keys.
  std::vector<std::pair<std::string, std::string>> gains;
};

/// Parse and check a scenario file; throws ScenarioFileError.
ScenarioFile load_scenario_file(const std::string& path);
/// Same, from text (`source_name` is used in messages).
ScenarioFile parse_scenario_text(const std::string& text, const std::string& source_name);

/// --road SPEC: `TYPE[:CLASS][,key=value...]` with the [road] keys (e.g. `iso8608:C`,
/// `iso8608:D,speed_mps=30,seed=4`, `bump,height_m=0.08,track=left`): replaces the scenario's road
/// (and, for any road but the paper's, turns bump stops and tyre lift-off on). `road_seed` gets the
/// spec's seed, if any. Throws ScenarioFileError ("--road SPEC:LINE:COL: ...").
void apply_road_spec(const std::string& spec, Scenario& scenario,
                     std::optional<std::uint64_t>& road_seed);

/// Every key a scenario file may hold, dotted ("road.enabled"), for --help and errors.
std::vector<std::string> scenario_file_keys();

}  // namespace sftc::sil
