#pragma once
// Estimate ρ̂ ∈ [0, 1] of each actuator's effectiveness, from two sources (README "Fault handling"):
// - the tracking residual (model.md §9b): ē = |P_d − P| low-passed [MPa]; 1 below `healthy`, 0
//   above `dead`, linear between. The adapted APID gains cannot serve: at τ = 1/30 s they barely
//   move under faults.
// - the actuator model (actuator_model_fdi.hpp): the commanded spool through its lag, the
//   pressure equation and the body's measured response give ρ by least squares.
// `FaultHandling::source` picks one or the smaller of both; `model-led` keeps the smaller of both
// for the control (allocation weight) and gives a separate fault estimate, which only the model
// can start, and only on a corner whose loss of tracking stands out (fault_estimate()). ρ̂ falls
// as fast as its source but
// recovers rate-limited, so the fault modes it drives (which shrink the residual and the command
// of a dead corner) cannot toggle themselves off and on.
#include "control/actuator_model_fdi.hpp"
#include "control/controller_params.hpp"
#include "control/real.hpp"

namespace sftc::fw {

class EffectivenessEstimator {
 public:
  EffectivenessEstimator() = default;
  /// Residual source only (the actuator model needs the vehicle).
  explicit EffectivenessEstimator(const FaultHandling& cfg) : cfg_(cfg) {}
  EffectivenessEstimator(const FaultHandling& cfg, const VehicleParams& vehicle, Real period_s)
      : cfg_(cfg), model_(cfg, vehicle, period_s), has_model_(true) {}

  void reset() {
    residual_mpa_.setZero();
    gate_residual_mpa_.setZero();
    rho_hat_.setOnes();
    fault_rho_hat_.setOnes();
    model_.reset();
  }
  /// One period with the residuals P_d − P [MPa] alone; returns ρ̂ per corner.
  Vec4 update(const Vec4& residual_mpa, Real dt_s);
  /// One period with the residuals and what the actuator model needs; returns ρ̂ per corner.
  Vec4 update(const Vec4& residual_mpa, const FdiInputs& in, Real dt_s);
  const Vec4& filtered_residual_mpa() const { return residual_mpa_; }
  /// The fault estimate of the last update: ρ̂ itself, except with `model-led` (see above).
  const Vec4& fault_estimate() const { return model_led() ? fault_rho_hat_ : rho_hat_; }
  /// The actuator model's unclamped least-squares ρ (1 when the model is not used).
  const Vec4& model_rho() const { return model_.rho(); }

 private:
  Vec4 residual_target() const;
  /// Corner c's gate residual is model_gate_relative times the others' (see FaultHandling).
  bool stands_out(Eigen::Index c) const;
  /// `target`, but at most `recovery_rate_per_s` above `last`: falls at once, rises slowly.
  Vec4 rise_limited(const Vec4& target, const Vec4& last, Real dt_s) const;
  Vec4 recover_limited(const Vec4& target, Real dt_s);
  bool model_led() const { return has_model_ && cfg_.source == EffectivenessSource::kModelLed; }

  FaultHandling cfg_{};
  ActuatorModelFdi model_{};
  bool has_model_ = false;
  Vec4 residual_mpa_ = Vec4::Zero();
  Vec4 gate_residual_mpa_ = Vec4::Zero();  ///< |P_d − P| over `model_gate_filter_s` [MPa]
  Vec4 rho_hat_ = Vec4::Ones();            ///< the control's ρ̂ (allocation weight)
  Vec4 fault_rho_hat_ = Vec4::Ones();      ///< the fault estimate when model-led
};

}  // namespace sftc::fw
