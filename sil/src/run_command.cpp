// sftc-sil run: one scenario with one controller, plus the passive (and, with faults, the nominal)
// reference runs its metrics need.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <stdexcept>

#include "sil/commands.hpp"
#include "sil/bus_harness.hpp"
#include "sil/plant_link.hpp"
#include "sil/controller_config.hpp"
#include "sil/controller_variant.hpp"
#include "sil/experiment.hpp"
#include "sil/run_output.hpp"
#include "sil/scenario_file.hpp"

namespace sftc::sil {
namespace {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string builtin_list() {
  std::string s;
  for (const char* const* n = builtin_scenario_names(); *n != nullptr; ++n) s += (s.empty() ? "" : ", ") + std::string(*n);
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
    throw UsageError("--scenario '" + name_or_file + "' is neither a built-in scenario (" + builtin_list() +
                     ") nor a readable TOML scenario file");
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
  for (const auto& v : controller_param_values(fw::ControllerParams{})) s += (s.empty() ? "" : ", ") + v.key;
  return "; expected one of: " + s + " (units: sftc-sil run --help)";
}

/// The experiment options both bus processes get, so they build the same experiment.
std::vector<std::string> child_args(const RunOptions& o, const Experiment& e) {
  std::vector<std::string> a{"--scenario", o.scenario, "--controller", e.controller, "--seed",
                             std::to_string(e.seed), "--duration", std::to_string(e.scenario.duration_s)};
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", o.tau_s);
  a.insert(a.end(), {"--tau", buf});
  std::snprintf(buf, sizeof buf, "%.17g", o.period_s);
  a.insert(a.end(), {"--period", buf});
  for (const auto& s : o.sets) a.insert(a.end(), {"--set", s});
  if (o.sensors) a.insert(a.end(), {"--sensors", *o.sensors});
  return a;
}

}  // namespace

int resolve_experiment(const RunOptions& o, Experiment& e) {
  try {
    const ScenarioFile sf = resolve_scenario(o.scenario);
    std::string controller;
    if (o.controller && sf.controller && *o.controller != *sf.controller) {
      throw UsageError("--controller " + *o.controller + " differs from controller = \"" + *sf.controller +
                       "\" in " + o.scenario + "; give one or make them agree");
    }
    if (o.controller) controller = *o.controller;
    else if (sf.controller) controller = *sf.controller;
    else throw UsageError("no controller: give --controller " + controller_variant_list());
    if (!controller_variant(controller, kDefaultTau)) {
      throw UsageError("--controller must be one of " + controller_variant_list() + ", got '" + controller + "'");
    }
    Scenario scenario = sf.scenario;
    if (o.duration_s) {
      if (!(*o.duration_s > 0.0)) throw UsageError("--duration expects a number of seconds > 0");
      scenario.duration_s = *o.duration_s;
    }
    if (o.sensors) {
      if (*o.sensors == "off") scenario.sensors = plant::SensorSpec{};
      else if (*o.sensors == "datasheet") scenario.sensors = plant::datasheet_sensors();
      else throw UsageError("--sensors must be off or datasheet, got '" + *o.sensors + "'");
    }
    ParamOverrides overrides = sf.gains;
    for (auto& kv : parse_sets(o.sets)) overrides.push_back(std::move(kv));
    const std::uint64_t seed = o.seed ? *o.seed : (sf.seed ? *sf.seed : 1);
    try {
      e = make_experiment(scenario, controller, seed, o.tau_s, o.period_s, overrides);
    } catch (const std::invalid_argument& err) {
      const std::string what = err.what();
      throw UsageError(what + (what.find("unknown controller parameter") == 0 ? key_hint() : ""));
    }
  } catch (const std::exception& err) {  // UsageError, ScenarioFileError
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  }
  return 0;
}

int run_command(const RunOptions& o) {
  Experiment e;
  if (const int rc = resolve_experiment(o, e); rc != 0) return rc;

  const std::string out_dir = o.out_dir ? *o.out_dir : "out/run/" + e.scenario.name + "-" + e.controller;
  RunResult run, passive, nominal;
  const bool faults = e.scenario.faults.any_fault();
  try {
    auto passive_f = std::async(std::launch::async, [&] { return run_in_process(passive_config(e)); });
    auto nominal_f = std::async(faults ? std::launch::async : std::launch::deferred,
                                [&] { return faults ? run_in_process(nominal_config(e)) : RunResult{}; });
    if (o.mode == "realtime" && (!o.bus || *o.bus == "inproc")) {
      throw std::invalid_argument("--mode realtime needs two processes on a bus: --bus udp:PORT or a SocketCAN interface");
    }
    if (!o.inject.empty() && (!o.bus || *o.bus == "inproc")) {
      throw std::invalid_argument("--inject needs the processes on a bus: --bus udp:PORT or a SocketCAN interface");
    }
    if (o.bus && *o.bus == "inproc") {
      std::filesystem::create_directories(out_dir);
      std::ofstream log(out_dir + "/bus.log");
      run = run_lockstep_in_process(run_config(e), &log);
    } else if (o.bus) {
      BusRunRequest request{*o.bus, child_args(o, e), out_dir, o.mode == "realtime", o.inject};
      if (const int rc = run_over_bus(request, run); rc != 0) return rc;
    } else {
      run = run_in_process(run_config(e));
    }
    passive = passive_f.get();
    nominal = nominal_f.get();
  } catch (const std::invalid_argument& err) {  // e.g. a period that is no multiple of the plant step
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  }

  const RunRecord record = make_record(e, run, compute_metrics(passive.trace), faults ? &nominal : nullptr);
  const std::string& dir = out_dir;
  try {
    write_run_files(dir, record, &run.trace);
  } catch (const std::exception& err) {
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  }
  print_summary(std::cout, record);
  std::cout << "wrote " << dir << "/trace.csv, " << dir << "/metrics.json\n";
  if (!passive.finite) std::cerr << "warning: the passive reference run is non-finite\n";
  if (faults && !nominal.finite) std::cerr << "warning: the nominal reference run is non-finite\n";
  return record.finite ? 0 : 1;
}

}  // namespace sftc::sil
