#include "sil/controller_variant.hpp"

#include "sil/controller_config.hpp"

namespace sftc::sil {

const std::vector<std::string>& controller_variant_names() {
  static const std::vector<std::string> names{"passive", "smc", "apid-smc", "apid-smc-fa"};
  return names;
}

std::string controller_variant_list() {
  std::string s;
  for (const auto& n : controller_variant_names()) s += (s.empty() ? "" : "|") + n;
  return s;
}

std::optional<fw::ControllerParams> controller_variant(const std::string& name, double spool_tau_s) {
  if (name == "apid-smc-fa") {
    fw::ControllerParams p = default_controller_params(fw::ControllerKind::kApidSmc, spool_tau_s);
    p.faults.reallocate = true;
    p.faults.follow_dead_corner = true;
    return p;
  }
  fw::ControllerKind kind{};
  if (!parse_controller_kind(name, kind)) return std::nullopt;
  return default_controller_params(kind, spool_tau_s);
}

}  // namespace sftc::sil
