#include "control/adaptive_pid.hpp"

#include <algorithm>
#include <cmath>

namespace sftc::fw {

AdaptivePid::AdaptivePid(const ApidGains& gains, const Guards& guards, const ValveModel& valve)
    : gains_(gains),
      guards_(guards),
      valve_(valve),
      theta0_(gains.kp0_per_s, gains.ki0_per_s2, gains.kd0),
      theta_(theta0_),
      loop_gain_ceiling_(gains.loop_gain_max),
      refractory_s_(Real(4) * gains.ringing_filter_s) {}

void AdaptivePid::reset() {
  theta_ = theta0_;
  integral_ = 0;
  loop_gain_ = 1;
  loop_gain_ceiling_ = gains_.loop_gain_max;
  // The energies start at zero: no verdict before they have filled (four time constants).
  refractory_s_ = Real(4) * gains_.ringing_filter_s;
  prev_spool_m_ = 0;
  spool_energy_m2_ = 0;
  spool_step_energy_m2_ = 0;
}

Real AdaptivePid::update_loop_gain(Real spool_m, Real dt_s) {
  // A loop past its margin rings near its crossover (≈ 200 Hz, the spool saturating in
  // alternating directions): there the command's step is as large as the command itself, while
  // a tracking loop's steps are (ωT)² ≈ 10⁻³–10⁻² of it at the road's 1–20 Hz.
  const Real step_m = spool_m - prev_spool_m_;
  prev_spool_m_ = spool_m;
  const Real a = dt_s / (gains_.ringing_filter_s + dt_s);
  spool_energy_m2_ += a * (spool_m * spool_m - spool_energy_m2_);
  spool_step_energy_m2_ += a * (step_m * step_m - spool_step_energy_m2_);
  refractory_s_ = std::max(refractory_s_ - dt_s, Real(0));
  if (refractory_s_ <= Real(0) && spool_step_energy_m2_ > gains_.ringing_share * spool_energy_m2_ &&
      spool_energy_m2_ > Real(0)) {
    loop_gain_ceiling_ = std::max(gains_.ringing_back_off * loop_gain_, gains_.loop_gain_min);
    loop_gain_ = loop_gain_ceiling_;
    refractory_s_ = gains_.ringing_refractory_s;
  } else {
    loop_gain_ = std::min(loop_gain_ + gains_.loop_gain_rise_per_s * dt_s, loop_gain_ceiling_);
  }
  return loop_gain_;
}

SpoolCommand AdaptivePid::step(const CornerSignals& in, Real dt_s, bool adapt, Real fault_blend) {
  const Real e = in.ref_mpa - in.meas_mpa;
  const Real e_dot = in.ref_rate_mpa_per_s - in.meas_rate_mpa_per_s;
  const Vec3 phi(e, integral_, e_dot);
  // The margin-seeking gain acts on a healthy car; the fault sets were tuned without it.
  const Real g = Real(1) + (Real(1) - fault_blend) * (loop_gain_ - Real(1));
  const Real u_bar = g * theta_.dot(phi);
  const SpoolCommand cmd =
      invert_valve(u_bar + in.load_flow_mpa_per_s, in.meas_mpa, gains_.flow_floor, valve_);
  if (gains_.loop_gain_max > Real(1)) update_loop_gain(cmd.spool_m, dt_s);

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
