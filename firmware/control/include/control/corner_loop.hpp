#pragma once
// What a corner pressure loop sees each period, and the valve flow function both loops invert.
#include "control/real.hpp"

namespace sftc::fw {

/// Pressures in MPa, rates in MPa/s.
struct CornerSignals {
  Real ref_mpa = 0;              ///< P_d
  Real ref_rate_mpa_per_s = 0;   ///< Ṗ_d
  Real meas_mpa = 0;             ///< P
  Real meas_rate_mpa_per_s = 0;  ///< Ṗ
  /// Load-flow feed-forward added to ū: the flow the strut's motion and the leak take, αA_p·v̂ + βP
  /// (README "Ride control"; 0 with the paper's law).
  Real load_flow_mpa_per_s = 0;
};

struct SpoolCommand {
  Real spool_m = 0;
  bool saturated = false;  ///< the spool limit clipped the command
};

/// Valve physics constants the loops invert (controller's nominal model).
struct ValveModel {
  Real supply_mpa = 0;     ///< P_s
  Real gamma_si = 0;       ///< γ [N/(m^{5/2} kg^{1/2})]
  Real spool_limit_m = 0;  ///< ≤ 0 disables saturation
};

/// Spool command that makes the valve deliver ū [MPa/s] at pressure P: u = ū/(γ·f_f) with
/// f_f = √max(P_s − sgn(ū)P, floor·P_s) [Pa^½] (paper eq. (42), floored to stay invertible).
SpoolCommand invert_valve(Real rate_mpa_per_s, Real pressure_mpa, Real flow_floor,
                          const ValveModel& valve);

}  // namespace sftc::fw
