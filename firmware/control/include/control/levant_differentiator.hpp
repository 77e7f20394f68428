#pragma once
// Second-order sliding-mode differentiator (Levant 1998/2003; paper eqs. (44)-(45), α0 = 0):
//   ν0 = −λ0|z0 − f|^{2/3} sgn(z0 − f) + z1,   ż0 = ν0
//   ν1 = −λ1|z1 − ν0|^{1/2} sgn(z1 − ν0) + z2, ż1 = ν1
//   ż2 = −α1 sgn(z1 − ν0)
// z1 estimates ḟ, z2 estimates f̈. Discretized with explicit Euler plus the Taylor terms of the
// homogeneous discrete differentiator (Livne & Levant 2014), which keeps z0 and z1 accurate when
// the sampling step is coarse.
#include "control/controller_params.hpp"
#include "control/real.hpp"

namespace sftc::fw {

class LevantDifferentiator {
 public:
  LevantDifferentiator() = default;
  explicit LevantDifferentiator(const DifferentiatorGains& gains);

  /// Start at f with zero derivative estimates.
  void reset(Real f);
  /// Forget the state; the next update() starts from its sample.
  void restart() { started_ = false; }
  /// Advance one sample of period dt_s [s]; returns the derivative estimate ḟ.
  Real update(Real f, Real dt_s);

  /// Estimates at the time of the last sample (the internal state runs one step ahead).
  Real value() const { return value_; }
  Real derivative() const { return rate_; }
  Real second_derivative() const { return z2_; }

 private:
  Real lambda0_ = 0;
  Real lambda1_ = 0;
  Real alpha1_ = 0;
  Real z0_ = 0;
  Real z1_ = 0;
  Real z2_ = 0;
  Real value_ = 0;
  Real rate_ = 0;
  bool started_ = false;
};

}  // namespace sftc::fw
