#include "experiment/controller_config.hpp"

#include "control/gain_sets.hpp"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>

namespace sftc::sil {
namespace {

using fw::Real;

struct Entry {
  const char* unit;
  std::function<Real*(fw::ControllerParams&)> real;
  std::function<bool*(fw::ControllerParams&)> flag;
};

std::map<std::string, Entry> registry() {
  std::map<std::string, Entry> r;
  const auto real = [&r](const char* key, const char* unit, auto get) {
    r[key] = Entry{unit, get, nullptr};
  };
  const auto flag = [&r](const char* key, auto get) { r[key] = Entry{"bool", nullptr, get}; };
  const char* axes[] = {"z", "theta", "phi"};
  for (int a = 0; a < 3; ++a) {
    const std::string ax = axes[a];
    r["smc.lambda." + ax] = Entry{"1/s", [a](auto& p) { return &p.smc.lambda_per_s[a]; }, nullptr};
    r["smc.eta." + ax] = Entry{"m/s^2 | rad/s^2", [a](auto& p) { return &p.smc.eta[a]; }, nullptr};
    r["smc.epsilon." + ax] =
        Entry{"m/s | rad/s", [a](auto& p) { return &p.smc.epsilon[a]; }, nullptr};
    r["smc_fault.lambda." + ax] =
        Entry{"1/s", [a](auto& p) { return &p.smc_fault.lambda_per_s[a]; }, nullptr};
    r["smc_fault.eta." + ax] =
        Entry{"m/s^2 | rad/s^2", [a](auto& p) { return &p.smc_fault.eta[a]; }, nullptr};
    r["smc_fault.epsilon." + ax] =
        Entry{"m/s | rad/s", [a](auto& p) { return &p.smc_fault.epsilon[a]; }, nullptr};
  }
  real("passive_filter", "s", [](auto& p) { return &p.passive_filter_s; });
  real("passive_observer", "Hz", [](auto& p) { return &p.passive_observer_hz; });
  real("apid.kp0", "1/s", [](auto& p) { return &p.apid.kp0_per_s; });
  real("apid.ki0", "1/s^2", [](auto& p) { return &p.apid.ki0_per_s2; });
  real("apid.kd0", "-", [](auto& p) { return &p.apid.kd0; });
  real("apid.lambda", "1/s", [](auto& p) { return &p.apid.lambda_per_s; });
  real("apid.gamma_p", "SI(MPa)", [](auto& p) { return &p.apid.adapt_rate[0]; });
  real("apid.gamma_i", "SI(MPa)", [](auto& p) { return &p.apid.adapt_rate[1]; });
  real("apid.gamma_d", "SI(MPa)", [](auto& p) { return &p.apid.adapt_rate[2]; });
  real("apid.gain_floor", "x initial", [](auto& p) { return &p.apid.gain_floor; });
  real("apid.gain_ceiling", "x initial", [](auto& p) { return &p.apid.gain_ceiling; });
  real("apid.fault_gain_ceiling", "x initial", [](auto& p) { return &p.apid.fault_gain_ceiling; });
  real("apid.integral_limit", "MPa*s", [](auto& p) { return &p.apid.integral_limit_mpa_s; });
  real("apid.flow_floor", "x P_s", [](auto& p) { return &p.apid.flow_floor; });
  real("apid.loop_gain_max", "x", [](auto& p) { return &p.apid.loop_gain_max; });
  real("apid.loop_gain_rise", "1/s", [](auto& p) { return &p.apid.loop_gain_rise_per_s; });
  real("apid.ringing_filter", "s", [](auto& p) { return &p.apid.ringing_filter_s; });
  real("apid.ringing_share", "-", [](auto& p) { return &p.apid.ringing_share; });
  real("apid.ringing_back_off", "-", [](auto& p) { return &p.apid.ringing_back_off; });
  real("apid.ringing_refractory", "s", [](auto& p) { return &p.apid.ringing_refractory_s; });
  real("apid.loop_gain_min", "x", [](auto& p) { return &p.apid.loop_gain_min; });
  real("pressure_smc.switching", "MPa/s",
       [](auto& p) { return &p.pressure_smc.switching_mpa_per_s; });
  real("pressure_smc.boundary", "MPa", [](auto& p) { return &p.pressure_smc.boundary_mpa; });
  real("differentiator.lipschitz", "MPa/s^3", [](auto& p) { return &p.differentiator.lipschitz; });
  real("differentiator.k0", "-", [](auto& p) { return &p.differentiator.k0; });
  real("differentiator.k1", "-", [](auto& p) { return &p.differentiator.k1; });
  real("differentiator.k2", "-", [](auto& p) { return &p.differentiator.k2; });
  real("period", "s", [](auto& p) { return &p.period_s; });
  flag("guards.clamp_pressure_ref", [](auto& p) { return &p.guards.clamp_pressure_ref; });
  real("guards.pressure_ref_fraction", "x P_s",
       [](auto& p) { return &p.guards.pressure_ref_fraction; });
  flag("guards.prioritize_tilt", [](auto& p) { return &p.guards.prioritize_tilt; });
  real("guards.tilt_share", "x limit", [](auto& p) { return &p.guards.tilt_share; });
  flag("guards.saturate_spool", [](auto& p) { return &p.guards.saturate_spool; });
  real("guards.spool_limit", "m", [](auto& p) { return &p.guards.spool_limit_m; });
  flag("guards.anti_windup", [](auto& p) { return &p.guards.anti_windup; });
  flag("guards.project_gains", [](auto& p) { return &p.guards.project_gains; });
  flag("guards.reject_non_finite", [](auto& p) { return &p.guards.reject_non_finite; });
  flag("faults.estimate_effectiveness", [](auto& p) { return &p.faults.estimate_effectiveness; });
  real("faults.residual_filter", "s", [](auto& p) { return &p.faults.residual_filter_s; });
  real("faults.residual_healthy", "MPa", [](auto& p) { return &p.faults.residual_healthy_mpa; });
  real("faults.residual_dead", "MPa", [](auto& p) { return &p.faults.residual_dead_mpa; });
  flag("faults.reallocate", [](auto& p) { return &p.faults.reallocate; });
  real("faults.q_min", "-", [](auto& p) { return &p.faults.q_min; });
  flag("faults.follow_dead_corner", [](auto& p) { return &p.faults.follow_dead_corner; });
  flag("faults.schedule_smc_gains", [](auto& p) { return &p.faults.schedule_smc_gains; });
  flag("faults.bypass_dead_corner", [](auto& p) { return &p.faults.bypass_dead_corner; });
  real("faults.bypass_below", "-", [](auto& p) { return &p.faults.bypass_below; });
  real("faults.bypass_confirm", "s", [](auto& p) { return &p.faults.bypass_confirm_s; });
  real("faults.follow_stiffness", "-", [](auto& p) { return &p.faults.follow_stiffness; });
  real("faults.follow_filter", "s", [](auto& p) { return &p.faults.follow_filter_s; });
  real("faults.recovery_rate", "1/s", [](auto& p) { return &p.faults.recovery_rate_per_s; });
  real("faults.model_gate", "MPa", [](auto& p) { return &p.faults.model_gate_mpa; });
  real("faults.model_gate_filter", "s", [](auto& p) { return &p.faults.model_gate_filter_s; });
  real("faults.model_motion_weight", "-", [](auto& p) { return &p.faults.model_motion_weight; });
  real("faults.model_gate_relative", "-", [](auto& p) { return &p.faults.model_gate_relative; });
  for (int a = 0; a < 3; ++a) {
    r[std::string("faults.follow_scale.") + axes[a]] =
        Entry{"m | rad", [a](auto& p) { return &p.faults.follow_scale[a]; }, nullptr};
  }
  flag("ride.enabled", [](auto& p) { return &p.ride.enabled; });
  for (int a = 0; a < 3; ++a) {
    r[std::string("ride.skyhook.") + axes[a]] =
        Entry{"1/s", [a](auto& p) { return &p.ride.skyhook_per_s[a]; }, nullptr};
  }
  real("ride.body_follow", "s", [](auto& p) { return &p.ride.body_follow_s; });
  real("ride.groundhook", "N*s/m", [](auto& p) { return &p.ride.groundhook_ns_per_m; });
  real("ride.damper_cancel", "N*s/m", [](auto& p) { return &p.ride.damper_cancel_ns_per_m; });
  real("ride.wheel_follow", "s", [](auto& p) { return &p.ride.wheel_follow_s; });
  real("ride.load_flow_feedforward", "-", [](auto& p) { return &p.ride.load_flow_feedforward; });
  // Lift-off guard (README "Ride control" step 6).
  real("ride.tyre_load_filter", "s", [](auto& p) { return &p.ride.tyre_load_filter_s; });
  real("ride.deflection_follow", "s", [](auto& p) { return &p.ride.deflection_follow_s; });
  real("ride.lift_guard_below", "-", [](auto& p) { return &p.ride.lift_guard_below; });
  real("ride.lift_guard_gain", "N/N", [](auto& p) { return &p.ride.lift_guard_gain; });
  flag("ride.lift_guard_drops_skyhook", [](auto& p) { return &p.ride.lift_guard_drops_skyhook; });
  real("ride.lift_guard_band", "-", [](auto& p) { return &p.ride.lift_guard_band; });
  return r;
}

const std::map<std::string, Entry>& entries() {
  static const std::map<std::string, Entry> r = registry();
  return r;
}

}  // namespace

std::string set_controller_param(fw::ControllerParams& params, const std::string& key,
                                 const std::string& value) {
  if (key == "derivative_source") {
    if (value == "levant") {
      params.derivative_source = fw::DerivativeSource::kLevant;
    } else if (value == "backward-difference") {
      params.derivative_source = fw::DerivativeSource::kBackwardDifference;
    } else {
      return "'derivative_source' expects levant or backward-difference, got '" + value + "'";
    }
    return {};
  }
  if (key == "faults.source") {  // where ρ̂ comes from (README "Fault detection")
    if (value == "residual") {
      params.faults.source = fw::EffectivenessSource::kResidual;
    } else if (value == "actuator-model") {
      params.faults.source = fw::EffectivenessSource::kActuatorModel;
    } else if (value == "both") {
      params.faults.source = fw::EffectivenessSource::kBoth;
    } else if (value == "model-led") {
      params.faults.source = fw::EffectivenessSource::kModelLed;
    } else {
      return "'faults.source' expects residual, actuator-model, both or model-led, got '" + value +
             "'";
    }
    return {};
  }
  const auto it = entries().find(key);
  if (it == entries().end()) return "unknown controller parameter '" + key + "'";
  if (it->second.flag) {
    if (value == "1" || value == "true") {
      *it->second.flag(params) = true;
    } else if (value == "0" || value == "false") {
      *it->second.flag(params) = false;
    } else {
      return "'" + key + "' expects true or false, got '" + value + "'";
    }
    return {};
  }
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || !std::isfinite(v)) {
    return "'" + key + "' expects a finite number [" + it->second.unit + "], got '" + value + "'";
  }
  *it->second.real(params) = static_cast<Real>(v);
  return {};
}

std::vector<std::string> controller_param_keys() {
  std::vector<std::string> keys;
  keys.emplace_back("derivative_source [levant|backward-difference]");
  keys.emplace_back("faults.source [residual|actuator-model|both|model-led]");
  for (const auto& [k, e] : entries()) keys.push_back(k + " [" + e.unit + "]");
  return keys;
}

std::vector<ControllerParamValue> controller_param_values(const fw::ControllerParams& params) {
  fw::ControllerParams copy = params;  // the registry hands out mutable pointers
  std::vector<ControllerParamValue> values;
  for (const auto& [k, e] : entries()) {
    ControllerParamValue v{k, e.unit, static_cast<bool>(e.flag), 0.0};
    v.value = v.is_flag ? (*e.flag(copy) ? 1.0 : 0.0) : static_cast<double>(*e.real(copy));
    values.push_back(v);
  }
  return values;
}

bool parse_controller_kind(const std::string& name, fw::ControllerKind& kind) {
  if (name == "passive")
    kind = fw::ControllerKind::kPassive;
  else if (name == "smc")
    kind = fw::ControllerKind::kSmc;
  else if (name == "apid-smc")
    kind = fw::ControllerKind::kApidSmc;
  else
    return false;
  return true;
}

fw::ControllerParams default_controller_params(fw::ControllerKind kind, double spool_tau_s) {
  return fw::default_params_for_spool(kind, spool_tau_s);
}

}  // namespace sftc::sil
