#include "experiment/run_options.hpp"

#include <cmath>
#include <cstdio>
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

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// What the run can hold and the float firmware can represent (issue 12): limits in
/// run_limits_help().
void check_run_limits(const Experiment& e) {
  const double d = e.scenario.duration_s, step = e.scenario.plant.step_s;
  const double period = static_cast<double>(e.params.period_s);
  if (!(period >= kMinPeriod_s && period <= kMaxPeriod_s))
    throw UsageError("--period " + number(period) + " s is outside [" + number(kMinPeriod_s) +
                     ", " + number(kMaxPeriod_s) + "] s");
  if (!(d >= period && d <= kMaxDuration_s))
    throw UsageError("duration " + number(d) + " s is outside [one control period (" +
                     number(period) + " s), " + number(kMaxDuration_s) + " s]");
  if (!(step >= kMinPlantStep_s && step <= period))
    throw UsageError("plant step " + number(step) + " s is outside [" + number(kMinPlantStep_s) +
                     " s, the control period " + number(period) + " s]");
  const fw::ControllerParams defaults{};
  const auto given = controller_param_values(e.params);
  const auto nominal = controller_param_values(defaults);
  double floor = 0, ceiling = 0, fault_ceiling = 0;
  for (std::size_t i = 0; i < given.size(); ++i) {
    const auto& v = given[i];
    // A float gain: beyond FLT_MAX it would be +-inf in the firmware.
    if (!std::isfinite(v.value))
      throw UsageError(v.key + " is not a finite float (|value| must be <= 3.4e38)");
    if (!v.is_flag && v.value < 0 && i < nominal.size() && nominal[i].value >= 0)
      throw UsageError(v.key + " = " + number(v.value) + " must be >= 0");
    if (v.key == "apid.gain_floor") floor = v.value;
    if (v.key == "apid.gain_ceiling") ceiling = v.value;
    if (v.key == "apid.fault_gain_ceiling") fault_ceiling = v.value;
  }
  if (floor > ceiling)
    throw UsageError("apid.gain_floor " + number(floor) + " exceeds apid.gain_ceiling " +
                     number(ceiling));
  if (floor > fault_ceiling)
    throw UsageError("apid.gain_floor " + number(floor) + " exceeds apid.fault_gain_ceiling " +
                     number(fault_ceiling));
}

}  // namespace

std::string run_limits_help() {
  return "Limits: --duration in [one period, " + number(kMaxDuration_s) +
         "] s (2^32-1 periods of the shortest, the SYNC step counter; " +
         number(kMaxKeptTraceDuration_s) + " s in --mode realtime), --period in [" +
         number(kMinPeriod_s) + ", " + number(kMaxPeriod_s) + "] s, plant step in [" +
         number(kMinPlantStep_s) +
         " s, the period], gains finite as float (|x| <= 3.4e38) and >= 0 where the default is, "
         "apid.gain_floor <= apid.gain_ceiling and apid.fault_gain_ceiling, --seed in 0..2^64-1.";
}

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
  if (o.bypass) {
    if (*o.bypass != "on" && *o.bypass != "off")
      throw UsageError("--bypass must be on or off, got '" + *o.bypass + "'");
    scenario.plant.bypass.enabled = *o.bypass == "on";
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
  if (!(o.period_s >= kMinPeriod_s && o.period_s <= kMaxPeriod_s))
    throw UsageError("--period " + number(o.period_s) + " s is outside [" + number(kMinPeriod_s) +
                     ", " + number(kMaxPeriod_s) + "] s");
  if (!(std::isfinite(scenario.duration_s) && scenario.duration_s <= kMaxDuration_s))
    throw UsageError("duration " + number(scenario.duration_s) + " s exceeds " +
                     number(kMaxDuration_s) + " s");
  if (o.mode == "realtime" && scenario.duration_s > kMaxKeptTraceDuration_s)
    throw UsageError("duration " + number(scenario.duration_s) + " s exceeds " +
                     number(kMaxKeptTraceDuration_s) +
                     " s in --mode realtime (the real-time plant keeps its whole trace)");
  if (!(o.tau_s > 0 && o.tau_s <= 10))
    throw UsageError("--tau " + number(o.tau_s) + " s is outside (0, 10] s");
  try {
    Experiment e = make_experiment(scenario, controller, seed, o.tau_s, o.period_s, overrides);
    check_run_limits(e);
    return e;
  } catch (const std::invalid_argument& err) {
    const std::string what = err.what();
    throw UsageError(what + (what.find("unknown controller parameter") == 0 ? key_hint() : ""));
  }
}

}  // namespace sftc::sil
