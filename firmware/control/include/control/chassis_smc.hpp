#pragma once
// Chassis sliding-mode controller (paper Section III-A, eq. (21) with boundary layer) on heave z,
// pitch θ and roll φ. The passive body terms f_f18, f_f20, f_f22 need unmeasured wheel states
// (model.md §5 item 9); they are estimated from y alone by time-delay estimation: the body
// acceleration seen over the last period minus what the measured actuator pressures explain, or
// (passive_observer_hz > 0) by a second-order disturbance observer on the measured rates.
#include "control/controller_params.hpp"
#include "control/real.hpp"

namespace sftc::fw {

/// Body pose and rates as measured: (z [m], θ [rad], φ [rad]) and their rates.
struct BodyMeasurement {
  Vec3 pose = Vec3::Zero();
  Vec3 rate = Vec3::Zero();
};

/// Desired body trajectory x_d with ẋ_d and ẍ_d (zero when keeping the body level).
struct BodyReference {
  Vec3 pose = Vec3::Zero();
  Vec3 rate = Vec3::Zero();
  Vec3 accel = Vec3::Zero();
};

class ChassisSmc {
 public:
  ChassisSmc() = default;
  ChassisSmc(const ChassisSmcGains& gains, const VehicleParams& vehicle)
      : ChassisSmc(gains, gains, vehicle) {}
  /// `fault_gains` are blended in by step()'s fault_blend (gain scheduling on ρ̂).
  ChassisSmc(const ChassisSmcGains& gains, const ChassisSmcGains& fault_gains,
             const VehicleParams& vehicle, Real passive_filter_s = Real(0),
             Real passive_observer_hz = Real(0));

  void reset();
  /// Desired generalized actuator forces [u_z N, u_θ N·m, u_φ N·m] for this period;
  /// fault_blend ∈ [0, 1] moves the gains from nominal (0) to the fault set (1).
  Vec3 step(const BodyMeasurement& body, const Vec4& pressure_pa, const BodyReference& ref,
            Real dt_s, Real fault_blend = Real(0));
  /// Latest estimate of the passive body accelerations [f18 m/s², f20, f22 rad/s²].
  const Vec3& passive_estimate() const { return passive_; }

 private:
  /// Body accelerations that the four actuator forces A_p·P produce, before the cos factors.
  Vec3 actuator_accel(const Vec4& pressure_pa) const;

  ChassisSmcGains gains_{};
  ChassisSmcGains fault_gains_{};
  Mat34 w_ = Mat34::Zero();
  Vec3 inertia_ = Vec3::Ones();  // (M, I_yy, I_xx)
  Real piston_area_m2_ = 0;
  Real passive_filter_s_ = 0;
  Real observer_l1_ = 0;  ///< 2ζω of the disturbance observer [1/s] (0: time-delay estimate)
  Real observer_l2_ = 0;  ///< ω² [1/s²]
  Vec3 rate_estimate_ = Vec3::Zero();
  Vec3 prev_rate_ = Vec3::Zero();
  Vec4 prev_pressure_pa_ = Vec4::Zero();
  Vec3 passive_ = Vec3::Zero();
  bool have_previous_ = false;
};

}  // namespace sftc::fw
