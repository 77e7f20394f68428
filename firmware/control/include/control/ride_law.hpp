#pragma once
// Ride law for real roads (README "Ride control"): in place of the chassis SMC's "hold the body at
// inertial zero", a skyhook on the body rates above the road's low frequencies (below them the
// body rides on its springs, so travel stays what the conventional car's is) and a groundhook on
// each wheel, whose velocity is estimated from the measured pressure through the actuator's
// pressure equation (the spool through its known lag, the oil's stiffness and leak), and a
// lift-off guard on each wheel's tyre load estimated from the wheel's own force balance.
#include "control/controller_params.hpp"
#include "control/real.hpp"

namespace sftc::fw {

/// What the ride law asks of the actuators this period.
struct RideDemand {
  Vec3 body_force = Vec3::Zero();     ///< generalized [u_z N, u_θ N·m, u_φ N·m], through W⁺
  Vec4 wheel_force_n = Vec4::Zero();  ///< per corner, added after the allocation [N]
};

class RideLaw {
 public:
  RideLaw() = default;
  RideLaw(const RideGains& gains, const VehicleParams& vehicle, Real period_s);

  void reset();
  /// One period: body pose (z, θ, φ) and rates as measured, the measured pressures and the spool
  /// commands sent last period (the spool model's input).
  RideDemand step(const Vec3& pose, const Vec3& rate, const Vec4& pressure_pa,
                  const Vec4& last_spool_cmd_m);
  /// Latest estimates, for tests and traces: strut velocity ż_s − ż_u and wheel velocity ż_u [m/s].
  const Vec4& strut_velocity_mps() const { return strut_velocity_; }
  const Vec4& wheel_velocity_mps() const { return wheel_velocity_; }
  /// Latest estimate of each tyre's total load F_static + k_u·(z_r − z_u) [N] (low-passed).
  const Vec4& tyre_load_n() const { return tyre_load_n_; }
  /// Each corner's static tyre load, body share plus wheel, times g [N].
  const Vec4& static_tyre_load_n() const { return static_load_n_; }
  /// The flow [Pa/s] the strut's motion and the leak take at the measured pressures, αA_p·v̂ + βP.
  Vec4 load_flow_pa_per_s(const Vec4& pressure_pa) const {
    return alpha_ap_ * strut_velocity_ + beta_per_s_ * pressure_pa;
  }

 private:
  RideGains gains_{};
  Mat34 w_ = Mat34::Zero();
  Mat43 w_plus_ = Mat43::Zero();  ///< corner forces of a body demand, all corners healthy [N per N]
  Vec3 inertia_ = Vec3::Ones();   // (M, I_yy, I_xx)
  Real period_s_ = Real(1e-3);
  Real piston_area_m2_ = 0;
  Real supply_pa_ = 0;
  Real alpha_ap_ = 1;  ///< α·A_p [Pa/m]
  Real beta_per_s_ = 0;
  Real gamma_ = 0;
  Real spool_step_ = 0;  ///< 1 − e^{−T/τ}: the spool's exact first-order step over one period
  Real body_step_ = 0;   ///< T/(τ_body + T) of the body-rate low-pass
  Real wheel_step_ = 0;  ///< T/(τ_wheel + T) of the wheel-velocity low-pass
  Real tyre_step_ = 0;   ///< T/(τ_tyre + T) of the tyre-load low-pass
  Real deflection_keep_ = 1;  ///< τ_Δ/(τ_Δ + T): the leak of the strut-deflection integral
  Vec4 unsprung_kg_ = Vec4::Zero();
  Vec4 spring_n_per_m_ = Vec4::Zero();
  Vec4 damper_ns_per_m_ = Vec4::Zero();
  Vec4 static_load_n_ = Vec4::Zero();
  Vec3 rate_low_ = Vec3::Zero();
  Vec4 spool_m_ = Vec4::Zero();
  Vec4 prev_pressure_pa_ = Vec4::Zero();
  Vec4 strut_velocity_ = Vec4::Zero();
  Vec4 wheel_velocity_ = Vec4::Zero();
  Vec4 wheel_low_ = Vec4::Zero();
  Vec4 prev_wheel_velocity_ = Vec4::Zero();
  Vec4 deflection_m_ = Vec4::Zero();
  Vec4 tyre_load_n_ = Vec4::Zero();
  bool have_previous_ = false;
};

}  // namespace sftc::fw
