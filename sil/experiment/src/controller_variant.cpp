#include "experiment/controller_variant.hpp"

#include "experiment/controller_config.hpp"

namespace sftc::sil {

const std::vector<std::string>& controller_variant_names() {
  static const std::vector<std::string> names{"passive", "smc", "apid-smc", "apid-smc-realloc",
                                              "apid-smc-nofa"};
  return names;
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
  fw::ControllerKind kind{};
  if (!parse_controller_kind(name, kind)) return std::nullopt;
  return default_controller_params(kind, spool_tau_s);
}

}  // namespace sftc::sil
