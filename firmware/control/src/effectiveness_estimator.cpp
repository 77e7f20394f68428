#include "control/effectiveness_estimator.hpp"

#include <algorithm>
#include <array>
#include <cstddef>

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

bool EffectivenessEstimator::stands_out(Eigen::Index c) const {
  if (cfg_.model_gate_relative <= Real(0)) return true;
  // The lower median of the other corners not yet declared weak: a declared corner's loss of
  // tracking is its own, not the road's.
  std::array<Real, 3> others{};
  std::size_t n = 0;
  for (Eigen::Index o = 0; o < 4; ++o) {
    if (o != c && fault_rho_hat_[o] >= kWeakBelow) others[n++] = gate_residual_mpa_[o];
  }
  if (n == 0) return true;
  const Real a = others[0], b = others[1], lo = std::min(a, b);
  const Real median = n == 1 ? a : n == 2 ? lo : std::max(lo, std::min(std::max(a, b), others[2]));
  return gate_residual_mpa_[c] >= cfg_.model_gate_relative * median;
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
  Vec4 alarm_model = from_model;  // what may start model-led's alarm
  if (cfg_.model_gate_mpa > Real(0)) {
    const Real gate_blend = std::min(Real(1), dt_s / cfg_.model_gate_filter_s);
    gate_residual_mpa_ += gate_blend * (residual_mpa.cwiseAbs() - gate_residual_mpa_);
    for (Eigen::Index c = 0; c < 4; ++c) {
      // Held while weak and not tracking: a recovered corner tracks its shrunk reference. The
      // alarm holds by its own estimate (the control's weight also dips with the residual).
      const bool tracking = residual_mpa_[c] <= cfg_.residual_healthy_mpa;
      const bool failing = gate_residual_mpa_[c] >= cfg_.model_gate_mpa;
      if (!failing && (rho_hat_[c] >= Real(1) || tracking)) from_model[c] = Real(1);
      const bool alarm_held = fault_rho_hat_[c] < Real(1) && !tracking;
      if (model_led() && !alarm_held && !(failing && stands_out(c))) alarm_model[c] = Real(1);
    }
  }
  const Vec4 target = cfg_.source == EffectivenessSource::kActuatorModel
                          ? from_model
                          : Vec4(from_model.cwiseMin(residual_target()));
  recover_limited(target, dt_s);
  if (cfg_.source == EffectivenessSource::kModelLed) {
    // The fault estimate: the residual may lower a corner only once the model has found it weak
    // (or it is weak already), never start an alarm (a healthy actuator loses tracking on rough
    // roads too; a model's brief dip on such a road would otherwise let the residual in); and the
    // model starts one only where the corner's loss of tracking stands out from the others'.
    Vec4 fault_target = target;
    for (Eigen::Index c = 0; c < 4; ++c) {
      if (alarm_model[c] >= kWeakBelow && fault_rho_hat_[c] >= kWeakBelow) {
        fault_target[c] = alarm_model[c];
      }
    }
    fault_rho_hat_ = rise_limited(fault_target, fault_rho_hat_, dt_s);
  }
  return rho_hat_;
}

}  // namespace sftc::fw
