#include "firmware/chassis_smc.hpp"

#include <cmath>

#include "firmware/allocation.hpp"

namespace sftc::fw {

ChassisSmc::ChassisSmc(const ChassisSmcGains& gains, const ChassisSmcGains& fault_gains,
                       const VehicleParams& vehicle)
    : gains_(gains),
      fault_gains_(fault_gains),
      w_(allocation_matrix(vehicle)),
      inertia_(to_real(vehicle.body_mass_kg), to_real(vehicle.pitch_inertia_kgm2),
               to_real(vehicle.roll_inertia_kgm2)),
      piston_area_m2_(to_real(vehicle.piston_area_m2)) {}

void ChassisSmc::reset() {
  prev_rate_.setZero();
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
  if (have_previous_) {
    const Vec3 accel_seen = (body.rate - prev_rate_) / dt_s;
    const Vec4 mean_pressure = Real(0.5) * (pressure_pa + prev_pressure_pa_);
    passive_ = accel_seen - gain_scale.cwiseProduct(actuator_accel(mean_pressure));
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
