#include "control/ride_law.hpp"

#include <algorithm>
#include <cmath>

#include "control/allocation.hpp"

namespace sftc::fw {
namespace {

Real low_pass_step(Real time_constant_s, Real period_s) {
  return time_constant_s > Real(0) ? period_s / (time_constant_s + period_s) : Real(1);
}

}  // namespace

RideLaw::RideLaw(const RideGains& gains, const VehicleParams& vehicle, Real period_s)
    : gains_(gains),
      w_(allocation_matrix(vehicle)),
      w_plus_(weighted_right_inverse(w_, Vec4::Ones())),
      inertia_(to_real(vehicle.body_mass_kg), to_real(vehicle.pitch_inertia_kgm2),
               to_real(vehicle.roll_inertia_kgm2)),
      period_s_(period_s),
      piston_area_m2_(to_real(vehicle.piston_area_m2)),
      supply_pa_(to_real(vehicle.supply_pressure_pa)),
      alpha_ap_(to_real(vehicle.alpha_n_per_m5 * vehicle.piston_area_m2)),
      beta_per_s_(to_real(vehicle.beta_per_s)),
      gamma_(to_real(vehicle.gamma_flow)),
      spool_step_(to_real(1.0 - std::exp(-static_cast<double>(period_s) / vehicle.spool_tau_s))),
      body_step_(low_pass_step(gains.body_follow_s, period_s)),
      wheel_step_(low_pass_step(gains.wheel_follow_s, period_s)),
      tyre_step_(low_pass_step(gains.tyre_load_filter_s, period_s)),
      deflection_keep_(Real(1) - low_pass_step(gains.deflection_follow_s, period_s)) {
  for (std::size_t i = 0; i < 4; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    unsprung_kg_[c] = to_real(vehicle.unsprung_mass_kg[i]);
    spring_n_per_m_[c] = to_real(vehicle.spring_n_per_m[i]);
    damper_ns_per_m_[c] = to_real(vehicle.damper_ns_per_m[i]);
    static_load_n_[c] = to_real(vehicle.static_tyre_load_n(i));
  }
  tyre_load_n_ = static_load_n_;
}

void RideLaw::reset() {
  rate_low_.setZero();
  spool_m_.setZero();
  prev_pressure_pa_.setZero();
  strut_velocity_.setZero();
  wheel_velocity_.setZero();
  wheel_low_.setZero();
  prev_wheel_velocity_.setZero();
  deflection_m_.setZero();
  tyre_load_n_ = static_load_n_;
  have_previous_ = false;
}

RideDemand RideLaw::step(const Vec3& pose, const Vec3& rate, const Vec4& pressure_pa,
                         const Vec4& last_spool_cmd_m) {
  // The spool over the last period: the command sent then, through the first-order lag.
  const Vec4 spool_start = spool_m_;
  spool_m_ += spool_step_ * (last_spool_cmd_m - spool_m_);
  const bool first = !have_previous_;
  if (first) {
    rate_low_ = rate;
    prev_pressure_pa_ = pressure_pa;
  }
  // Strut velocity from Ṗ = −βP − αA_p(ż_s − ż_u) + γ·sgn(Δ)√|Δ|·x_v, Δ = P_s − sgn(x_v)P, over
  // the last period (mean pressure and spool, backward-difference Ṗ).
  const Vec4 spool_mean = Real(0.5) * (spool_start + spool_m_);
  const Vec4 p_mean = Real(0.5) * (pressure_pa + prev_pressure_pa_);
  for (Eigen::Index i = 0; i < 4; ++i) {
    const Real drop = supply_pa_ - (spool_mean[i] >= Real(0) ? p_mean[i] : -p_mean[i]);
    const Real root = std::sqrt(std::abs(drop));
    const Real flow = gamma_ * (drop >= Real(0) ? root : -root) * spool_mean[i];
    const Real p_dot =
        have_previous_ ? (pressure_pa[i] - prev_pressure_pa_[i]) / period_s_ : Real(0);
    strut_velocity_[i] = (flow - beta_per_s_ * p_mean[i] - p_dot) / alpha_ap_;
  }
  prev_pressure_pa_ = pressure_pa;
  have_previous_ = true;

  // Body-point velocity above each corner, ż_s,i = ż + l_x cos θ θ̇ + l_y cos φ φ̇.
  const Vec3 rate_scaled(rate[0], std::cos(pose[1]) * rate[1], std::cos(pose[2]) * rate[2]);
  const Vec4 body_point = w_.transpose() * rate_scaled;
  wheel_velocity_ = body_point - strut_velocity_;
  if (first) prev_wheel_velocity_ = wheel_velocity_;

  // Tyre load from the wheel's force balance m_u·z̈_u = k_s·Δ + c_s·v − A_p·P + F_t,dyn: no road
  // height needed. Δ is v̂ integrated with a leak (its slow drift would bias the spring force).
  deflection_m_ = deflection_keep_ * deflection_m_ + period_s_ * strut_velocity_;
  const Vec4 wheel_accel = (wheel_velocity_ - prev_wheel_velocity_) / period_s_;
  prev_wheel_velocity_ = wheel_velocity_;
  const Vec4 suspension_n = spring_n_per_m_.cwiseProduct(deflection_m_) +
                            damper_ns_per_m_.cwiseProduct(strut_velocity_) -
                            piston_area_m2_ * pressure_pa;
  const Vec4 tyre_now = static_load_n_ + unsprung_kg_.cwiseProduct(wheel_accel) - suspension_n;
  tyre_load_n_ += tyre_step_ * (tyre_now - tyre_load_n_);

  // Skyhook above the body-follow corner: the body follows the road's low frequencies on its
  // springs (no position loop, so the travel stays the spring's), and is held still above it.
  rate_low_ += body_step_ * (rate - rate_low_);
  RideDemand d;
  d.body_force = -inertia_.cwiseProduct(gains_.skyhook_per_s.cwiseProduct(rate - rate_low_));
  // Groundhook above the wheel-follow corner: the wheel's road-following motion is left alone,
  // its hop (≈ 10 Hz) is damped by pushing the wheel against its own velocity.
  wheel_low_ += wheel_step_ * (wheel_velocity_ - wheel_low_);
  d.wheel_force_n = gains_.groundhook_ns_per_m * (wheel_velocity_ - wheel_low_);
  // Lift-off guard: a corner whose tyre load falls below the threshold gets a push on the wheel
  // in proportion to the deficit, its damper back (the damper cancel's price is wheel damping)
  // and, optionally, its share of the skyhook taken back (at the unloading that share is what
  // pulls the wheel up: measured −2 MPa at a lift-off on iso-c-30).
  // The hand-over is a ramp across the band, not a switch: the law stays continuous.
  Vec4 skyhook_share_n = Vec4::Zero();
  if (gains_.lift_guard_drops_skyhook) skyhook_share_n = w_plus_ * d.body_force;
  const bool guard = gains_.lift_guard_gain > Real(0);
  for (Eigen::Index i = 0; i < 4; ++i) {
    const Real deficit_n =
        std::max(gains_.lift_guard_below * static_load_n_[i] - tyre_load_n_[i], Real(0));
    const Real band_n = gains_.lift_guard_band * static_load_n_[i];
    Real engaged = Real(0);  // 0 … 1 across the band (a zero band: the switch at the threshold)
    if (guard && deficit_n > Real(0)) engaged = deficit_n >= band_n ? Real(1) : deficit_n / band_n;
    const Real push_n = guard ? gains_.lift_guard_gain * deficit_n : Real(0);
    d.wheel_force_n[i] += push_n - engaged * skyhook_share_n[i] +
                          (Real(1) - engaged) * gains_.damper_cancel_ns_per_m * strut_velocity_[i];
  }
  return d;
}

}  // namespace sftc::fw
