#include "experiment/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"

namespace sftc::sil {

namespace {
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

fw::ControllerParams make_controller_params(const std::string& variant, double tau_s,
                                            double& period_s, const ParamOverrides& overrides) {
  if (!(tau_s > 0.0) || !std::isfinite(tau_s)) {
    throw std::invalid_argument("tau must be a number of seconds > 0, got " + fmt(tau_s));
  }
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw std::invalid_argument("period must be a number of seconds > 0, got " + fmt(period_s));
  }
  auto params = controller_variant(variant, tau_s);
  if (!params) {
    throw std::invalid_argument("unknown controller '" + variant + "'; expected " +
                                controller_variant_list());
  }
  params->period_s = static_cast<fw::Real>(period_s);
  for (const auto& [key, value] : overrides) {
    const std::string err = set_controller_param(*params, key, value);
    if (!err.empty()) throw std::invalid_argument(err);
    if (key == "period") {
      period_s = std::strtod(value.c_str(), nullptr);
      if (!(period_s > 0.0))
        throw std::invalid_argument("'period' must be > 0, got '" + value + "'");
    }
  }
  // The explicit-Euler observer is stable for ω·T below ~0.83; keep a margin.
  const double observer_wt =
      2.0 * 3.14159265358979 * static_cast<double>(params->passive_observer_hz) * period_s;
  if (params->passive_observer_hz < 0 || observer_wt >= 0.8) {
    throw std::invalid_argument(
        "'passive_observer' must be >= 0 Hz and below 0.8/(2*pi*period) = " +
        fmt(0.8 / (2.0 * 3.14159265358979 * period_s)) + " Hz, got " +
        fmt(static_cast<double>(params->passive_observer_hz)));
  }
  if (params->passive_filter_s < 0) {
    throw std::invalid_argument("'passive_filter' must be >= 0 s, got " +
                                fmt(static_cast<double>(params->passive_filter_s)));
  }
  return *params;
}

Experiment make_experiment(const Scenario& scenario, const std::string& variant, std::uint64_t seed,
                           double tau_s, double period_s, const ParamOverrides& overrides) {
  Experiment e;
  e.scenario = scenario;
  e.controller = variant;
  e.seed = seed;
  e.tau_s = tau_s;
  e.period_s = period_s;
  // The ECU is configured for the car it runs on: with bypass valves it opens a dead corner's.
  // README "Ride control": on a road scenario APID-SMC runs the ride law, on the paper's the
  // paper's law. Explicit overrides come last, so they have the last word.
  ParamOverrides with_hardware;
  if (scenario.plant.bypass.enabled)
    with_hardware.emplace_back("faults.bypass_dead_corner", "true");
  if (is_road_scenario(scenario)) with_hardware.emplace_back("ride.enabled", "true");
  with_hardware.insert(with_hardware.end(), overrides.begin(), overrides.end());
  e.params = make_controller_params(variant, tau_s, e.period_s, with_hardware);
  const bool law_overridden = std::any_of(overrides.begin(), overrides.end(), [](const auto& kv) {
    return kv.first == "ride.enabled";
  });
  if (e.params.kind != fw::ControllerKind::kApidSmc && !law_overridden) {
    e.params.ride.enabled = false;  // the SMC baseline stays the baseline
  }
  return e;
}

Scenario nominal_reference(const Scenario& scenario) {
  Scenario s = scenario;
  s.name = "nominal";
  s.faults = plant::FaultSchedule::healthy();
  s.uncertain = false;
  return s;
}

RunConfig run_config(const Experiment& e) {
  RunConfig c;
  c.scenario = e.scenario;
  c.scenario.plant.actuators_removed = actuators_removed(e.controller);
  c.controller = e.params;
  c.seed = e.seed;
  return c;
}

RunConfig passive_config(const Experiment& e) {
  RunConfig c = run_config(e);
  double period = e.period_s;
  c.scenario.plant.actuators_removed = false;
  c.controller = make_controller_params("passive", e.tau_s, period, {});
  return c;
}

RunConfig conventional_config(const Experiment& e) {
  RunConfig c = run_config(e);
  double period = e.period_s;
  c.scenario.plant.actuators_removed = true;
  c.controller = make_controller_params(kConventional, e.tau_s, period, {});
  return c;
}

RunConfig nominal_config(const Experiment& e) {
  RunConfig c = run_config(e);
  c.scenario = nominal_reference(e.scenario);
  return c;
}

NominalComparison::NominalComparison(const Experiment& e, const Metrics& passive)
    : config_(nominal_config(e)), loop_(config_), recovery_(passive) {}

void NominalComparison::add(const TraceRow& run_row) {
  ++run_rows_;
  TraceRow nominal_row;
  if (nominal_ended_ || !loop_.next(nominal_row)) {
    nominal_ended_ = true;
    return;  // unequal lengths: never recovered (finish)
  }
  ++nominal_rows_;
  recovery_.add(run_row, nominal_row);
}

Recovery NominalComparison::finish(bool run_finite) {
  TraceRow row;
  while (!nominal_ended_ && loop_.next(row)) ++nominal_rows_;
  nominal_ended_ = true;
  if (run_finite && loop_.result().finite && run_rows_ == nominal_rows_) return recovery_.result();
  return Recovery{};
}

RunRecord make_record(const Experiment& e, const RunResult& run, const Metrics& passive,
                      const RunResult* nominal, const RideReferences& ride_refs) {
  RunRecord r;
  r.scenario = e.scenario.name;
  r.controller = e.controller;
  if (is_seeded(e.scenario)) r.seed = e.seed;
  r.ride = run.ride;
  r.ride_locked = ride_refs.locked;
  r.ride_conventional = ride_refs.conventional;
  r.tau_s = e.tau_s;
  r.period_s = e.period_s;
  r.duration_s = e.scenario.duration_s;
  r.finite = run.finite;
  r.metrics = run.metrics;
  r.passive = passive;
  r.params = e.params;
  if (e.scenario.faults.any_fault() && run.recovery) {
    r.recovery = run.recovery;
  } else if (e.scenario.faults.any_fault()) {
    if (nominal == nullptr)
      throw std::logic_error("make_record: a fault scenario needs the nominal run");
    if (run.finite && nominal->finite && run.trace.size() == nominal->trace.size()) {
      r.recovery = recovery_times(run.trace, nominal->trace, passive);
    } else {
      r.recovery = Recovery{};
    }
  }
  return r;
}

}  // namespace sftc::sil
