#pragma once
// Adaptive PID per electrohydraulic actuator (paper Section III-B, eqs. (26)-(43), adaptation
// (40)), in the positive-gain form of model.md §4.2: e = P_d − P, ū = θᵀφ with φ = [e, ∫e, ė], S =
// ė + λe, θ̇ = +Γ S φ; spool command from ū by eq. (42) (see invert_valve).
#include "control/controller_params.hpp"
#include "control/corner_loop.hpp"
#include "control/real.hpp"

namespace sftc::fw {

class AdaptivePid {
 public:
  AdaptivePid() = default;
  AdaptivePid(const ApidGains& gains, const Guards& guards, const ValveModel& valve);

  void reset();
  /// One period. `adapt` = false freezes the gains (e.g. DEGRADED mode); `fault_blend` ∈ [0, 1]
  /// moves the projection box's ceiling from gain_ceiling to fault_gain_ceiling.
  SpoolCommand step(const CornerSignals& in, Real dt_s, bool adapt, Real fault_blend = Real(0));

  /// Current gains θ = [k_p 1/s, k_I 1/s², k_d].
  const Vec3& gains() const { return theta_; }
  Real integral_mpa_s() const { return integral_; }
  /// Current margin-seeking loop gain g (1 when off).
  Real loop_gain() const { return loop_gain_; }

 private:
  /// One period of the margin-seeking gain from the command just sent; returns g.
  Real update_loop_gain(Real spool_m, Real dt_s);

  ApidGains gains_{};
  Guards guards_{};
  ValveModel valve_{};
  Vec3 theta0_ = Vec3::Zero();
  Vec3 theta_ = Vec3::Zero();
  Real integral_ = 0;
  // Margin-seeking loop gain (ApidGains "Issue 11 robustness").
  Real loop_gain_ = 1;          ///< g, multiplies ū
  Real loop_gain_ceiling_ = 1;  ///< current ceiling of g
  Real refractory_s_ = 0;       ///< time left before the next back-off may act [s]
  Real prev_spool_m_ = 0;
  Real spool_energy_m2_ = 0;       ///< low-passed u²
  Real spool_step_energy_m2_ = 0;  ///< low-passed (u_k − u_{k−1})²
};

}  // namespace sftc::fw
