#pragma once
// Estimate ρ̂ ∈ [0, 1] of each actuator's effectiveness from its tracking residual (model.md §9b):
// ē = |P_d − P| low-passed [MPa]; ρ̂ = 1 below `healthy`, 0 above `dead`, linear between.
// ρ̂ falls as fast as ē rises but recovers rate-limited, so the fault modes it drives (which shrink
// the residual of a dead corner) cannot toggle themselves off and on.
// The adapted APID gains cannot serve: at τ = 1/30 s they barely move under faults.
#include "control/controller_params.hpp"
#include "control/real.hpp"

namespace sftc::fw {

class EffectivenessEstimator {
 public:
  EffectivenessEstimator() = default;
  explicit EffectivenessEstimator(const FaultHandling& cfg) : cfg_(cfg) {}

  void reset() {
    residual_mpa_.setZero();
    rho_hat_.setOnes();
  }
  /// One period with the residuals P_d − P [MPa]; returns ρ̂ per corner.
  Vec4 update(const Vec4& residual_mpa, Real dt_s);
  const Vec4& filtered_residual_mpa() const { return residual_mpa_; }

 private:
  FaultHandling cfg_{};
  Vec4 residual_mpa_ = Vec4::Zero();
  Vec4 rho_hat_ = Vec4::Ones();
};

}  // namespace sftc::fw
