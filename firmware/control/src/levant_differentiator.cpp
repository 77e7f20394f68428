#include "control/levant_differentiator.hpp"

#include <cmath>

namespace sftc::fw {
namespace {
Real sgn(Real v) {
  if (v > Real(0)) return Real(1);
  return v < Real(0) ? Real(-1) : Real(0);
}
/// |v|^p·sgn(v), the homogeneous power of sliding-mode differentiators.
Real signed_power(Real v, Real p) {
  return std::pow(std::abs(v), p) * sgn(v);
}
}  // namespace

LevantDifferentiator::LevantDifferentiator(const DifferentiatorGains& gains)
    : lambda0_(gains.k0 * std::cbrt(gains.lipschitz)),
      lambda1_(gains.k1 * std::sqrt(gains.lipschitz)),
      alpha1_(gains.k2 * gains.lipschitz) {}

void LevantDifferentiator::reset(Real f) {
  z0_ = f;
  z1_ = 0;
  z2_ = 0;
  value_ = f;
  rate_ = 0;
  started_ = true;
}

Real LevantDifferentiator::update(Real f, Real dt_s) {
  if (!started_) reset(f);
  const Real sigma = z0_ - f;
  const Real nu0 = -lambda0_ * signed_power(sigma, Real(2) / Real(3)) + z1_;
  const Real nu1 = -lambda1_ * signed_power(z1_ - nu0, Real(0.5)) + z2_;
  const Real nu2 = -alpha1_ * sgn(z1_ - nu0);
  z0_ += dt_s * nu0 + Real(0.5) * dt_s * dt_s * z2_;
  z1_ += dt_s * nu1;
  z2_ += dt_s * nu2;
  // The update moved the state to t_k + T; step back with its own Taylor terms to report at t_k.
  rate_ = z1_ - dt_s * z2_;
  value_ = z0_ - dt_s * z1_ + Real(0.5) * dt_s * dt_s * z2_;
  return rate_;
}

}  // namespace sftc::fw
