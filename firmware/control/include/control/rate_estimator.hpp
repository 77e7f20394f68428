#pragma once
// The derivative a corner loop uses: Levant's differentiator or a backward difference, by config.
#include "control/controller_params.hpp"
#include "control/levant_differentiator.hpp"

namespace sftc::fw {

class RateEstimator {
 public:
  RateEstimator() = default;
  RateEstimator(DerivativeSource source, const DifferentiatorGains& gains)
      : source_(source), levant_(gains) {}

  void reset() {
    levant_.restart();
    started_ = false;
  }
  /// Feed one sample of period dt_s; returns the rate estimate (0 on the first sample).
  Real update(Real f, Real dt_s) {
    if (source_ == DerivativeSource::kLevant) return levant_.update(f, dt_s);
    const Real rate = started_ ? (f - previous_) / dt_s : Real(0);
    previous_ = f;
    started_ = true;
    return rate;
  }

 private:
  DerivativeSource source_ = DerivativeSource::kBackwardDifference;
  LevantDifferentiator levant_{};
  Real previous_ = 0;
  bool started_ = false;
};

}  // namespace sftc::fw
