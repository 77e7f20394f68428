#pragma once
// Named controller set-ups the runner and the campaign use: the three of the paper's comparison
// plus the fault-aware variant (APID-SMC with re-allocation and the follow-the-dead-corner mode).
#include <optional>
#include <string>
#include <vector>

#include "firmware/controller_params.hpp"

namespace sftc::sil {

/// passive, smc, apid-smc, apid-smc-fa (in that order).
const std::vector<std::string>& controller_variant_names();
/// "passive|smc|apid-smc|apid-smc-fa", for --help and errors.
std::string controller_variant_list();

/// Defaults for `name` at spool time constant `spool_tau_s` (default_controller_params, and for
/// apid-smc-fa faults.reallocate = faults.follow_dead_corner = true); empty for an unknown name.
std::optional<fw::ControllerParams> controller_variant(const std::string& name, double spool_tau_s);

}  // namespace sftc::sil
