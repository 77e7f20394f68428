#include "experiment/run_options.hpp"

#include <filesystem>

#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "experiment/scenario_file.hpp"

namespace sftc::sil {
namespace {

std::string builtin_list() {
  std::string s;
  for (const char* const* n = builtin_scenario_names(); *n != nullptr; ++n)
    s += (s.empty() ? "" : ", ") + std::string(*n);
  return s;
}

ScenarioFile resolve_scenario(const std::string& name_or_file) {
  if (auto builtin = builtin_scenario(name_or_file)) {
    ScenarioFile sf;
    sf.scenario = *builtin;
    return sf;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(name_or_file, ec)) {
    throw UsageError("--scenario '" + name_or_file + "' is neither a built-in scenario (" +
                     builtin_list() + ") nor a readable TOML scenario file");
  }
  return load_scenario_file(name_or_file);
}

ParamOverrides parse_sets(const std::vector<std::string>& sets) {
  ParamOverrides o;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--set expects key=value (e.g. --set apid.kp0=12000), got '" + s + "'");
    }
    o.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  return o;
}

std::string key_hint() {
  std::string s;
  for (const auto& v : controller_param_values(fw::ControllerParams{}))
    s += (s.empty() ? "" : ", ") + v.key;
  return "; expected one of: " + s + " (units: sftc-sil run --help)";
}

}  // namespace

Experiment resolve_experiment(const RunOptions& o) {
  const ScenarioFile sf = resolve_scenario(o.scenario);
  std::string controller;
  if (o.controller && sf.controller && *o.controller != *sf.controller) {
    throw UsageError("--controller " + *o.controller + " differs from controller = \"" +
                     *sf.controller + "\" in " + o.scenario + "; give one or make them agree");
  }
  if (o.controller)
    controller = *o.controller;
  else if (sf.controller)
    controller = *sf.controller;
  else
    throw UsageError("no controller: give --controller " + controller_variant_list());
  if (!controller_variant(controller, kDefaultTau)) {
    throw UsageError("--controller must be one of " + controller_variant_list() + ", got '" +
                     controller + "'");
  }
  Scenario scenario = sf.scenario;
  if (o.duration_s) {
    if (!(*o.duration_s > 0.0)) throw UsageError("--duration expects a number of seconds > 0");
    scenario.duration_s = *o.duration_s;
  }
  if (o.sensors) {
    if (*o.sensors == "off")
      scenario.sensors = plant::SensorSpec{};
    else if (*o.sensors == "datasheet")
      scenario.sensors = plant::datasheet_sensors();
    else
      throw UsageError("--sensors must be off or datasheet, got '" + *o.sensors + "'");
  }
  std::optional<std::uint64_t> road_seed;
  if (o.road) {
    try {
      apply_road_spec(*o.road, scenario, road_seed);
    } catch (const ScenarioFileError& err) {
      throw UsageError(err.what());
    }
  }
  ParamOverrides overrides = sf.gains;
  for (auto& kv : parse_sets(o.sets)) overrides.push_back(std::move(kv));
  const std::uint64_t seed = o.seed ? *o.seed : (road_seed ? *road_seed : (sf.seed ? *sf.seed : 1));
  try {
    return make_experiment(scenario, controller, seed, o.tau_s, o.period_s, overrides);
  } catch (const std::invalid_argument& err) {
    const std::string what = err.what();
    throw UsageError(what + (what.find("unknown controller parameter") == 0 ? key_hint() : ""));
  }
}

}  // namespace sftc::sil
