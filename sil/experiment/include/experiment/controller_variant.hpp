#pragma once
// Named controller set-ups the runner and the campaign use: the three of the paper's comparison
// (apid-smc with its fault modes) and two ablations of the fault handling.
#include <optional>
#include <string>
#include <vector>

#include "control/controller_params.hpp"

namespace sftc::sil {

/// The same car with its actuators removed: springs and dampers only (a plant option,
/// PlantOptions::actuators_removed, chosen by this name; the controller underneath is passive).
inline constexpr const char* kConventional = "conventional";

/// passive, conventional, smc, apid-smc, apid-smc-realloc, apid-smc-nofa (in that order).
const std::vector<std::string>& controller_variant_names();
/// "passive|conventional|smc|...", for --help and errors.
std::string controller_variant_list();
/// Whether the variant runs the plant with its actuators removed (only "conventional").
bool actuators_removed(const std::string& variant);
/// How reports name a variant: passive is "locked struts (paper's passive)".
std::string controller_variant_label(const std::string& variant);

/// Defaults for `name` at spool time constant `spool_tau_s` (default_controller_params; the
/// ablations switch fault modes off); empty for an unknown name.
std::optional<fw::ControllerParams> controller_variant(const std::string& name, double spool_tau_s);

}  // namespace sftc::sil
