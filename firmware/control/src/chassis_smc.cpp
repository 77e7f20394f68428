#include "control/chassis_smc.hpp"

#include <cmath>

#include "control/allocation.hpp"

namespace sftc::fw {

ChassisSmc::ChassisSmc(const ChassisSmcGains& gains, const ChassisSmcGains& fault_gains,
                       const VehicleParams& vehicle, Real passive_filter_s,
                       Real passive_observer_hz)
    : gains_(gains),
      fault_gains_(fault_gains),
      w_(allocation_matrix(vehicle)),
      inertia_(to_real(vehicle.body_mass_kg), to_real(vehicle.pitch_inertia_kgm2),
               to_real(vehicle.roll_inertia_kgm2)),
      piston_area_m2_(to_real(vehicle.piston_area_m2)),
      passive_filter_s_(passive_filter_s) {
  const Real omega = Real(6.2831853F) * passive_observer_hz;  // ζ = 1: no overshoot
  observer_l1_ = Real(2) * omega;
  observer_l2_ = omega * omega;
}

void ChassisSmc::reset() {
  prev_rate_.setZero();
  rate_estimate_.setZero();
  prev_pressure_pa_.setZero();
  passive_.setZero();
  have_previous_ = false;
}

Vec3 ChassisSmc::actuator_accel(const Vec4& pressure_pa) const {
  return (w_ * (piston_area_m2_ * pressure_pa)).cwiseQuotient(inertia_);
}

Vec3 ChassisSmc::step(const BodyMeasurement& body, const Vec4& pressure_pa,
                      const BodyReference& ref, Real dt_s, Real fault_blend) {
  // cos θ and cos φ scale the pitch and roll channels (G_θ, G_φ of the paper).
  const Vec3 gain_scale(Real(1), std::cos(body.pose[1]), std::cos(body.pose[2]));
  if (observer_l2_ > Real(0)) {
    // v̂' = a_act(P) + d̂ + l1 (v − v̂), d̂' = l2 (v − v̂): from v to d̂ this is ω²s/(s² + 2ωs + ω²),
    // a derivative behind a second-order low-pass, so rate noise above ω rolls off instead of
    // being amplified by 1/T as in the time-delay estimate.
    if (!have_previous_) rate_estimate_ = body.rate;
    const Vec3 innovation = body.rate - rate_estimate_;
    passive_ += dt_s * observer_l2_ * innovation;
    rate_estimate_ += dt_s * (gain_scale.cwiseProduct(actuator_accel(pressure_pa)) + passive_ +
                              observer_l1_ * innovation);
  } else if (have_previous_) {
    const Vec3 accel_seen = (body.rate - prev_rate_) / dt_s;
    const Vec4 mean_pressure = Real(0.5) * (pressure_pa + prev_pressure_pa_);
    const Vec3 raw = accel_seen - gain_scale.cwiseProduct(actuator_accel(mean_pressure));
    if (passive_filter_s_ > Real(0)) {
      passive_ += (dt_s / (passive_filter_s_ + dt_s)) * (raw - passive_);
    } else {
      passive_ = raw;
    }
  }
  prev_rate_ = body.rate;
  prev_pressure_pa_ = pressure_pa;
  have_previous_ = true;

  const auto blend = [fault_blend](const Vec3& nominal, const Vec3& fault) -> Vec3 {
    return nominal + fault_blend * (fault - nominal);
  };
  const Vec3 lambda = blend(gains_.lambda_per_s, fault_gains_.lambda_per_s);
  const Vec3 eta = blend(gains_.eta, fault_gains_.eta);
  const Vec3 epsilon = blend(gains_.epsilon, fault_gains_.epsilon);
  const Vec3 e = ref.pose - body.pose;
  const Vec3 e_dot = ref.rate - body.rate;
  const Vec3 s = e_dot + lambda.cwiseProduct(e);
  const Vec3 psi = ref.accel - passive_ + lambda.cwiseProduct(e_dot);
  const Vec3 switching = eta.cwiseProduct(s.cwiseQuotient(s.cwiseAbs() + epsilon));
  // u_j = (ψ_j + u_s,j)/G_j with G = (1/M, cos θ/I_yy, cos φ/I_xx).
  return (psi + switching).cwiseProduct(inertia_).cwiseQuotient(gain_scale);
}

}  // namespace sftc::fw
