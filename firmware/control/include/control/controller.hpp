#pragma once
// The firmware core: one step() per control period from the measured outputs y to four spool
// commands. Chassis SMC → W⁺ allocation → pressure loop per corner (APID, or the baseline SMC).
// Allocation-free: fixed-size Eigen only, no heap, no exceptions.
#include <array>
#include <cstdint>

#include "control/adaptive_pid.hpp"
#include "control/bypass_latch.hpp"
#include "control/chassis_smc.hpp"
#include "control/controller_params.hpp"
#include "control/dead_corner_reference.hpp"
#include "control/effectiveness_estimator.hpp"
#include "control/pressure_smc.hpp"
#include "control/rate_estimator.hpp"
#include "control/ride_law.hpp"

namespace sftc::fw {

/// The ten measured outputs y (model.md §2), SI units.
struct SensorSample {
  Vec4 pressure_pa = Vec4::Zero();  ///< P_fr, P_fl, P_rr, P_rl
  Vec3 pose = Vec3::Zero();         ///< z [m], θ [rad], φ [rad]
  Vec3 rate = Vec3::Zero();         ///< ż [m/s], θ̇ [rad/s], φ̇ [rad/s]
};

enum StatusFlag : std::uint8_t {
  kInputRejected = 1U << 0U,   ///< a non-finite input was rejected; spools held closed
  kSpoolSaturated = 1U << 1U,  ///< at least one spool command hit its limit
  kCornerWeak = 1U << 2U,      ///< some ρ̂ < 0.5
};

struct ControlOutput {
  Vec4 spool_cmd_m = Vec4::Zero();
  Vec4 pressure_ref_pa = Vec4::Zero();
  Vec4 effectiveness = Vec4::Ones();  ///< ρ̂ per corner: the fault estimate (reported, flagged)
  /// ρ̂ as the allocation and gain schedule use it (faults.source = model-led: the smaller of
  /// both sources; otherwise = effectiveness).
  Vec4 allocation_rho = Vec4::Ones();
  Vec3 body_ref = Vec3::Zero();  ///< x_d = (z_d, θ_d, φ_d)
  std::uint64_t time_us = 0;
  std::uint8_t flags = 0;
  /// Corners declared dead with their bypass opened (faults.bypass_dead_corner), latched.
  std::array<bool, kCorners> bypass_open{};
};

class Controller {
 public:
  explicit Controller(const ControllerParams& params);

  /// Back to the start-up state (integrators, gains, estimates).
  void reset();
  /// One control period; `now_us` is the sample time (monotonic). Freezes adaptation if !adapt.
  const ControlOutput& step(const SensorSample& y, std::uint64_t now_us, bool adapt = true);

  const ControlOutput& output() const { return out_; }
  const ControllerParams& params() const { return params_; }

 private:
  BodyReference body_reference(const SensorSample& y);
  /// `corner_extra_pa` is added per corner after the allocation, before the clamp.
  Vec4 pressure_reference_pa(const Vec3& forces, const Vec4& pressure_pa,
                             const Vec4& corner_extra_pa);

  ControllerParams params_;
  Mat34 w_;
  Mat43 w_plus_all_healthy_;  ///< (1/A_p)·Wᵀ(WWᵀ)⁻¹, the allocation while no corner is weak
  ChassisSmc smc_;
  RideLaw ride_;
  PerCorner<AdaptivePid> apid_{};
  PerCorner<PressureSmc> pressure_smc_{};
  PerCorner<RateEstimator> ref_rate_{};
  PerCorner<RateEstimator> meas_rate_{};
  EffectivenessEstimator effectiveness_;
  DeadCornerReference dead_corner_ref_;
  BypassLatch bypass_{};  ///< the corners declared dead (faults.bypass_dead_corner)
  ControlOutput out_{};
};

}  // namespace sftc::fw
