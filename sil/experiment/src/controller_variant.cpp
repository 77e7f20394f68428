#include "experiment/controller_variant.hpp"

#include "experiment/controller_config.hpp"

namespace sftc::sil {

const std::vector<std::string>& controller_variant_names() {
  static const std::vector<std::string> names{"passive",  "conventional",     "smc",
                                              "apid-smc", "apid-smc-realloc", "apid-smc-nofa"};
  return names;
}

bool actuators_removed(const std::string& variant) {
  return variant == kConventional;
}

std::string controller_variant_label(const std::string& variant) {
  if (variant == "passive") return "locked struts (paper's passive)";
  if (variant == kConventional) return "conventional (actuators removed)";
  return variant;
}

std::string controller_variant_list() {
  std::string s;
  for (const auto& n : controller_variant_names()) s += (s.empty() ? "" : "|") + n;
  return s;
}

std::optional<fw::ControllerParams> controller_variant(const std::string& name,
                                                       double spool_tau_s) {
  fw::ControllerParams p = default_controller_params(fw::ControllerKind::kApidSmc, spool_tau_s);
  if (name == "apid-smc-nofa") {
    // The paper's law with the ECU guards only: no ρ̂, so none of the fault modes engage.
    p.faults.estimate_effectiveness = false;
    p.guards.prioritize_tilt = false;
    return p;
  }
  if (name == "apid-smc-realloc") {
    // ρ̂-weighted allocation alone: no follow reference, no gain scheduling.
    p.faults.follow_dead_corner = false;
    p.faults.schedule_smc_gains = false;
    return p;
  }
  if (name == kConventional) {
    // The plant runs without actuators (run_config); the controller underneath commands nothing.
    return default_controller_params(fw::ControllerKind::kPassive, spool_tau_s);
  }
  fw::ControllerKind kind{};
  if (!parse_controller_kind(name, kind)) return std::nullopt;
  return default_controller_params(kind, spool_tau_s);
}

}  // namespace sftc::sil
