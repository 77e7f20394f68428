#pragma once
// Named controller set-ups the runner and the campaign use: the three of the paper's comparison
// (apid-smc with its fault modes) and two ablations of the fault handling.
#include <optional>
#include <string>
#include <vector>

#include "control/controller_params.hpp"

namespace sftc::sil {

/// passive, smc, apid-smc, apid-smc-realloc, apid-smc-nofa (in that order).
const std::vector<std::string>& controller_variant_names();
/// "passive|smc|apid-smc|apid-smc-realloc|apid-smc-nofa", for --help and errors.
std::string controller_variant_list();

/// Defaults for `name` at spool time constant `spool_tau_s` (default_controller_params; the
/// ablations switch fault modes off); empty for an unknown name.
std::optional<fw::ControllerParams> controller_variant(const std::string& name, double spool_tau_s);

}  // namespace sftc::sil
