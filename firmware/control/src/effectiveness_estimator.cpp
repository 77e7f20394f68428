#include "control/effectiveness_estimator.hpp"

#include <algorithm>

namespace sftc::fw {

Vec4 EffectivenessEstimator::update(const Vec4& residual_mpa, Real dt_s) {
  const Real blend = std::min(Real(1), dt_s / cfg_.residual_filter_s);
  residual_mpa_ += blend * (residual_mpa.cwiseAbs() - residual_mpa_);
  const Real span = cfg_.residual_dead_mpa - cfg_.residual_healthy_mpa;
  const Vec4 target = ((Vec4::Constant(cfg_.residual_dead_mpa) - residual_mpa_) / span)
                          .cwiseMax(Real(0))
                          .cwiseMin(Real(1));
  rho_hat_ = target.cwiseMin(rho_hat_ + Vec4::Constant(cfg_.recovery_rate_per_s * dt_s));
  return rho_hat_;
}

}  // namespace sftc::fw
