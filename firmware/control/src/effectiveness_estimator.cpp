#include "control/effectiveness_estimator.hpp"

#include <algorithm>

namespace sftc::fw {

Vec4 EffectivenessEstimator::residual_target() const {
  const Real span = cfg_.residual_dead_mpa - cfg_.residual_healthy_mpa;
  return ((Vec4::Constant(cfg_.residual_dead_mpa) - residual_mpa_) / span)
      .cwiseMax(Real(0))
      .cwiseMin(Real(1));
}

Vec4 EffectivenessEstimator::rise_limited(const Vec4& target, const Vec4& last, Real dt_s) const {
  return target.cwiseMin(last + Vec4::Constant(cfg_.recovery_rate_per_s * dt_s));
}

Vec4 EffectivenessEstimator::recover_limited(const Vec4& target, Real dt_s) {
  rho_hat_ = rise_limited(target, rho_hat_, dt_s);
  return rho_hat_;
}

Vec4 EffectivenessEstimator::update(const Vec4& residual_mpa, Real dt_s) {
  const Real blend = std::min(Real(1), dt_s / cfg_.residual_filter_s);
  residual_mpa_ += blend * (residual_mpa.cwiseAbs() - residual_mpa_);
  return recover_limited(residual_target(), dt_s);
}

Vec4 EffectivenessEstimator::update(const Vec4& residual_mpa, const FdiInputs& in, Real dt_s) {
  const Real blend = std::min(Real(1), dt_s / cfg_.residual_filter_s);
  residual_mpa_ += blend * (residual_mpa.cwiseAbs() - residual_mpa_);
  const bool use_model = has_model_ && cfg_.source != EffectivenessSource::kResidual;
  if (!use_model) return recover_limited(residual_target(), dt_s);
  const Real span = cfg_.model_healthy - cfg_.model_dead;
  Vec4 from_model = ((model_.update(in) - Vec4::Constant(cfg_.model_dead)) / span)
                        .cwiseMax(Real(0))
                        .cwiseMin(Real(1));
  if (cfg_.model_gate_mpa > Real(0)) {
    const Real gate_blend = std::min(Real(1), dt_s / cfg_.model_gate_filter_s);
    gate_residual_mpa_ += gate_blend * (residual_mpa.cwiseAbs() - gate_residual_mpa_);
    for (Eigen::Index c = 0; c < 4; ++c) {
      // Held while weak and not tracking: a recovered corner tracks its shrunk reference.
      const bool held = rho_hat_[c] < Real(1) && residual_mpa_[c] > cfg_.residual_healthy_mpa;
      const bool consistent = gate_residual_mpa_[c] >= cfg_.model_gate_mpa || held;
      if (!consistent) from_model[c] = Real(1);
    }
  }
  const Vec4 target = cfg_.source == EffectivenessSource::kActuatorModel
                          ? from_model
                          : Vec4(from_model.cwiseMin(residual_target()));
  recover_limited(target, dt_s);
  if (cfg_.source == EffectivenessSource::kModelLed) {
    // The fault estimate: the residual may lower a corner only once the model has found it weak
    // (or it is weak already), never start an alarm (a healthy actuator loses tracking on rough
    // roads too; a model's brief dip on such a road would otherwise let the residual in).
    Vec4 fault_target = target;
    for (Eigen::Index c = 0; c < 4; ++c) {
      if (from_model[c] >= kWeakBelow && fault_rho_hat_[c] >= kWeakBelow) {
        fault_target[c] = from_model[c];
      }
    }
    fault_rho_hat_ = rise_limited(fault_target, fault_rho_hat_, dt_s);
  }
  return rho_hat_;
}

}  // namespace sftc::fw
