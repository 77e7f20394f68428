// Levant's second-order sliding-mode differentiator (control/levant_differentiator.hpp).
//
// Accuracy order (Levant 2003, Livne & Levant 2014): with sampling step T, a signal whose third
// derivative is bounded by L, and a sample rounding error ε, after finite-time convergence
//   |z0 − f| ≤ μ0·(L·T³ + ε),   |z1 − ḟ| ≤ μ1·(L·T² + L^{1/3}·ε^{2/3}).
// The μ are not given in closed form; measured for gains (2, 1.5, 1.1) on the test signals below:
// μ1 ≈ 4.9 at 1 kHz (ramp ≈ 2), and the 10 kHz error sits on the float rounding term (μ1 ≈ 4).
// The bounds use μ = 8, i.e. ≈ 2× margin on the worst measurement.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "control/levant_differentiator.hpp"

namespace {

using sftc::fw::DifferentiatorGains;
using sftc::fw::LevantDifferentiator;
using sftc::fw::Real;

constexpr double kPi = 3.14159265358979323846;
constexpr double kAmplitude = 1.0;                                               // A of A·sin(ωt)
constexpr double kOmega = 2.0 * kPi * 1.0;                                       // 1 Hz
constexpr double kThirdDerivativeBound = kAmplitude * kOmega * kOmega * kOmega;  // Aω³ ≈ 248
// L = 2·Aω³: L must exceed sup|f⃛|; at L = Aω³ exactly the estimate has not converged after 3 s.
constexpr double kLipschitz = 2.0 * kThirdDerivativeBound;
constexpr double kConvergedAfter_s = 0.5;  // the transient from a zero initial derivative is over
constexpr double kRunFor_s = 3.0;
// μ of the accuracy order, ≈ 2× the worst measured constant (see the file comment).
constexpr double kAccuracyGain = 8.0;
// Sample rounding error ε of the firmware scalar at |f| ≤ 1 (float: 1.2e-7).
constexpr double kRounding = static_cast<double>(std::numeric_limits<Real>::epsilon());

DifferentiatorGains gains_with_lipschitz(double lipschitz) {
  DifferentiatorGains g;
  g.lipschitz = static_cast<Real>(lipschitz);
  g.k0 = Real(2.0);
  g.k1 = Real(1.5);
  g.k2 = Real(1.1);
  return g;
}

/// μ1·(L·T² + L^{1/3}·ε^{2/3}): the derivative-error bound of the accuracy order.
double derivative_bound(double lipschitz, double step_s, double rounding) {
  return kAccuracyGain *
         (lipschitz * step_s * step_s + std::cbrt(lipschitz) * std::pow(rounding, 2.0 / 3.0));
}

/// μ0·(L·T³ + ε): the value-error bound of the accuracy order.
double value_bound(double lipschitz, double step_s, double rounding) {
  return kAccuracyGain * (lipschitz * step_s * step_s * step_s + rounding);
}

struct TrackingError {
  double derivative = 0;  ///< max |update(f(t_k)) − ḟ(t_k)| after convergence
  double value = 0;       ///< max |value() − f(t_k)| after convergence
};

/// Feed A·sin(ωt) sampled at t_k = k·T and record the worst errors for t_k > kConvergedAfter_s,
/// comparing with f and ḟ at the time of the sample just consumed.
TrackingError track_sine(double lipschitz, double step_s) {
  LevantDifferentiator diff(gains_with_lipschitz(lipschitz));
  TrackingError worst;
  const long samples = std::lround(kRunFor_s / step_s);
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * step_s;
    const double f = kAmplitude * std::sin(kOmega * t);
    const double f_dot = kAmplitude * kOmega * std::cos(kOmega * t);
    const double estimate =
        static_cast<double>(diff.update(static_cast<Real>(f), static_cast<Real>(step_s)));
    if (t <= kConvergedAfter_s) continue;
    worst.derivative = std::max(worst.derivative, std::abs(estimate - f_dot));
    worst.value = std::max(worst.value, std::abs(static_cast<double>(diff.value()) - f));
  }
  return worst;
}

}  // namespace

// Property: at 1 kHz, after convergence, z1 tracks d/dt(A sin ωt) within μ1·(L·T² +
// L^{1/3}ε^{2/3}).
TEST_CASE("Levant derivative of a 1 Hz sine at 1 kHz stays within the L*T^2 accuracy bound",
          "[levant]") {
  constexpr double kStep_s = 1e-3;
  const TrackingError err = track_sine(kLipschitz, kStep_s);
  CHECK(err.derivative <= derivative_bound(kLipschitz, kStep_s, kRounding));
}

// Property: at 10 kHz the same bound holds (there the float rounding term dominates L·T²).
TEST_CASE("Levant derivative of a 1 Hz sine at 10 kHz stays within the L*T^2 accuracy bound",
          "[levant]") {
  constexpr double kStep_s = 1e-4;
  const TrackingError err = track_sine(kLipschitz, kStep_s);
  CHECK(err.derivative <= derivative_bound(kLipschitz, kStep_s, kRounding));
}

// Property: z0 tracks the sampled signal itself within μ0·(L·T³ + ε) at both sampling rates.
TEST_CASE("Levant z0 tracks the sampled sine within the L*T^3 accuracy bound", "[levant]") {
  constexpr double kStep1k_s = 1e-3;
  constexpr double kStep10k_s = 1e-4;
  CHECK(track_sine(kLipschitz, kStep1k_s).value <= value_bound(kLipschitz, kStep1k_s, kRounding));
  CHECK(track_sine(kLipschitz, kStep10k_s).value <= value_bound(kLipschitz, kStep10k_s, kRounding));
}

// Property: on a ramp (f⃛ = 0, so any L > 0 bounds it) the estimate converges in finite time to
// the slope and stays there up to the discrete chattering and rounding floor.
TEST_CASE("Levant derivative of a ramp converges to its slope", "[levant]") {
  constexpr double kSlope = 0.5;            // f = 0.5·t, exact in float at every sample's scale
  constexpr double kRampLipschitz = 100.0;  // small L: the floor μ1·L·T² is 8e-4 at 1 kHz
  constexpr double kStep_s = 1e-3;
  // Rounding at the ramp's largest value |f| = kSlope·kRunFor_s.
  constexpr double kRampRounding = kRounding * kSlope * kRunFor_s;
  LevantDifferentiator diff(gains_with_lipschitz(kRampLipschitz));
  double worst = 0;
  const long samples = std::lround(kRunFor_s / kStep_s);
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * kStep_s;
    const double estimate =
        static_cast<double>(diff.update(static_cast<Real>(kSlope * t), static_cast<Real>(kStep_s)));
    if (t > kConvergedAfter_s) worst = std::max(worst, std::abs(estimate - kSlope));
  }
  CHECK(worst <= derivative_bound(kRampLipschitz, kStep_s, kRampRounding));
}

// Property: the first sample initialises z0 to it with zero derivative estimates (no start-up
// kick).
TEST_CASE("Levant differentiator starts at its first sample with zero derivative", "[levant]") {
  constexpr Real kFirstSample = Real(3.25);
  constexpr Real kStep_s = Real(1e-3);
  LevantDifferentiator diff(gains_with_lipschitz(kLipschitz));
  const Real estimate = diff.update(kFirstSample, kStep_s);
  CHECK(estimate == Real(0));
  CHECK(diff.value() == kFirstSample);
  CHECK(diff.second_derivative() == Real(0));
}
