#pragma once
// Named access to every controller gain and switch, for scenario files and --set overrides.
#include <string>
#include <vector>

#include "control/controller_params.hpp"

namespace sftc::sil {

/// Set `key` (e.g. "apid.kp0", "smc.lambda.z", "guards.clamp_pressure_ref") to `value`; booleans
/// take 0/1/true/false. Returns an error message, empty on success.
std::string set_controller_param(fw::ControllerParams& params, const std::string& key,
                                 const std::string& value);
/// Every key set_controller_param accepts, with its unit, for --help and error messages.
std::vector<std::string> controller_param_keys();

/// One controller parameter's current value, for metrics.json and scenario-file checks.
struct ControllerParamValue {
  std::string key;   ///< as set_controller_param takes it, e.g. "apid.kp0"
  std::string unit;  ///< "bool" for switches
  bool is_flag = false;
  double value = 0;  ///< 0/1 for switches
};
/// Every key of controller_param_keys() (same order) with its value in `params`.
std::vector<ControllerParamValue> controller_param_values(const fw::ControllerParams& params);

/// passive | smc | apid-smc
bool parse_controller_kind(const std::string& name, fw::ControllerKind& kind);

/// Controller defaults for a spool time constant: the 1/30 s set, or the 3 ms set (README).
fw::ControllerParams default_controller_params(fw::ControllerKind kind, double spool_tau_s);

}  // namespace sftc::sil
