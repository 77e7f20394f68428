#include "control/adaptive_pid.hpp"

#include <algorithm>
#include <cmath>

namespace sftc::fw {

AdaptivePid::AdaptivePid(const ApidGains& gains, const Guards& guards, const ValveModel& valve)
    : gains_(gains),
      guards_(guards),
      valve_(valve),
      theta0_(gains.kp0_per_s, gains.ki0_per_s2, gains.kd0),
      theta_(theta0_) {}

void AdaptivePid::reset() {
  theta_ = theta0_;
  integral_ = 0;
}

SpoolCommand AdaptivePid::step(const CornerSignals& in, Real dt_s, bool adapt, Real fault_blend) {
  const Real e = in.ref_mpa - in.meas_mpa;
  const Real e_dot = in.ref_rate_mpa_per_s - in.meas_rate_mpa_per_s;
  const Vec3 phi(e, integral_, e_dot);
  const Real u_bar = theta_.dot(phi);
  const SpoolCommand cmd =
      invert_valve(u_bar + in.load_flow_mpa_per_s, in.meas_mpa, gains_.flow_floor, valve_);

  // Conditional integration: no integrating further into a saturated direction.
  const bool winding_up = cmd.saturated && (e * cmd.spool_m > Real(0));
  if (!(guards_.anti_windup && winding_up)) integral_ += e * dt_s;
  if (guards_.anti_windup) {
    integral_ = std::clamp(integral_, -gains_.integral_limit_mpa_s, gains_.integral_limit_mpa_s);
  }

  if (adapt && !(guards_.anti_windup && cmd.saturated)) {
    const Real s = e_dot + gains_.lambda_per_s * e;
    theta_ += dt_s * s * gains_.adapt_rate.cwiseProduct(phi);
    if (guards_.project_gains) {
      const Real ceiling =
          gains_.gain_ceiling + fault_blend * (gains_.fault_gain_ceiling - gains_.gain_ceiling);
      theta_ = theta_.cwiseMax(gains_.gain_floor * theta0_).cwiseMin(ceiling * theta0_);
    }
  }
  return cmd;
}

}  // namespace sftc::fw
