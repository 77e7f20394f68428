#pragma once
// Fault mode body reference: let the body follow a dead corner instead of fighting it.
// A dead actuator is a locked strut (stiffness αA_p² ≫ k_u), so its corner rides on the tyre and
// the tyre force k_u(z_r − z_u) ≈ A_p·P reaches the body whatever the healthy corners do. Holding
// the body level against it needs more force than three actuators have (model.md §9b). Instead the
// reference is the smallest body motion (in units of the passive RMS per axis) that puts each weak
// corner at the road height under it, estimated from y alone:
//   ẑ_r,i = z_s,i + P_i·(1/(αA_p) + A_p/k_u)     (strut deflection + tyre deflection)
// as a soft constraint weighted by (1 − ρ̂_i):  min ‖x/σ‖² + κ Σ (1−ρ̂_i)(w_iᵀx − ẑ_r,i)²/‖w̃_i‖².
#include "control/chassis_smc.hpp"
#include "control/controller_params.hpp"
#include "control/real.hpp"

namespace sftc::fw {

class DeadCornerReference {
 public:
  DeadCornerReference() = default;
  DeadCornerReference(const FaultHandling& cfg, const VehicleParams& vehicle);

  void reset();
  /// Reference for this period from the measured pose, pressures and ρ̂.
  BodyReference update(const Vec3& pose, const Vec4& pressure_pa, const Vec4& rho_hat, Real dt_s);

 private:
  FaultHandling cfg_{};
  Mat34 w_ = Mat34::Zero();  ///< rows: 1, lever x, lever y (small-angle corner heights)
  Real road_per_pa_ = 0;     ///< 1/(αA_p) + A_p/k_u [m/Pa]
  Vec3 filtered_ = Vec3::Zero();
  bool started_ = false;
};

}  // namespace sftc::fw
