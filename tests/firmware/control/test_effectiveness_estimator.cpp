// Actuator effectiveness estimate ρ̂ from the low-passed tracking residual
// (control/effectiveness_estimator.hpp, model.md §9b).
#include <catch2/catch.hpp>

#include "control/effectiveness_estimator.hpp"

namespace {

using sftc::fw::EffectivenessEstimator;
using sftc::fw::FaultHandling;
using sftc::fw::Real;
using sftc::fw::Vec4;

constexpr Real kPeriod_s = Real(1e-3);
// 2 s is 40 filter time constants (50 ms): the low-pass has settled to float precision.
constexpr int kSettle = 2000;
// ρ̂ is linear in ē; after settling ē is within a few float ulp of the input.
constexpr double kRhoTolerance = 1e-5;

// The tests pin their own estimator settings, so retuning the defaults does not move them.
FaultHandling pinned() {
  FaultHandling cfg;
  cfg.residual_filter_s = Real(0.05);
  cfg.residual_healthy_mpa = Real(1);
  cfg.residual_dead_mpa = Real(4);
  cfg.recovery_rate_per_s = Real(2);
  return cfg;
}

Vec4 settle(EffectivenessEstimator& est, const Vec4& residual_mpa) {
  Vec4 rho = Vec4::Ones();
  for (int k = 0; k < kSettle; ++k) rho = est.update(residual_mpa, kPeriod_s);
  return rho;
}

}  // namespace

// Property: a corner tracking its reference (zero residual) is fully effective, ρ̂ = 1.
TEST_CASE("Effectiveness estimate is one for a corner that tracks its reference",
          "[effectiveness]") {
  EffectivenessEstimator est(pinned());
  CHECK(settle(est, Vec4::Zero()) == Vec4::Ones());
}

// Property: a sustained residual at or beyond `dead` (either sign) gives ρ̂ = 0; one between
// healthy and dead gives the linear interpolation (dead − ē)/(dead − healthy).
TEST_CASE("Effectiveness estimate falls linearly from healthy to dead residual",
          "[effectiveness]") {
  const FaultHandling cfg = pinned();
  const Real midway = Real(0.5) * (cfg.residual_healthy_mpa + cfg.residual_dead_mpa);
  EffectivenessEstimator est(cfg);
  const Vec4 rho = settle(est, Vec4(0, Real(-10), Real(10), midway));
  CHECK(rho[0] == Real(1));
  CHECK(rho[1] == Real(0));
  CHECK(rho[2] == Real(0));
  CHECK(static_cast<double>(rho[3]) == Approx(0.5).margin(kRhoTolerance));
}

// Property: a single large sample does not declare a corner dead: the residual is low-passed
// (after one period ē = |r|·T/τ_f).
TEST_CASE("Effectiveness estimate ignores a one-period residual spike", "[effectiveness]") {
  constexpr Real kSpike_mpa = Real(10);
  const FaultHandling cfg = pinned();
  EffectivenessEstimator est(cfg);
  const Vec4 rho = est.update(Vec4::Constant(kSpike_mpa), kPeriod_s);
  CHECK(static_cast<double>(est.filtered_residual_mpa()[0]) ==
        Approx(static_cast<double>(kSpike_mpa * kPeriod_s / cfg.residual_filter_s))
            .epsilon(kRhoTolerance));
  CHECK(rho == Vec4::Ones());
}

// Property: ρ̂ falls with the residual but recovers at most recovery_rate·T per period, so a fault
// mode that shrinks a dead corner's residual cannot switch itself off at once.
TEST_CASE("Effectiveness estimate recovers no faster than its rate limit", "[effectiveness]") {
  constexpr Real kDead_mpa = Real(10);
  constexpr int kRecoveryPeriods = 100;  // 0.1 s: ē has fallen to 1.3 MPa (unlimited ρ̂ ≈ 0.9)
  const FaultHandling cfg = pinned();
  EffectivenessEstimator est(cfg);
  REQUIRE(settle(est, Vec4::Constant(kDead_mpa)) == Vec4::Zero());
  Vec4 rho = Vec4::Zero();
  for (int k = 0; k < kRecoveryPeriods; ++k) rho = est.update(Vec4::Zero(), kPeriod_s);
  const double rate_limited =
      static_cast<double>(cfg.recovery_rate_per_s * kPeriod_s) * kRecoveryPeriods;
  // Unlimited, ρ̂ would already be back at (dead − ē)/(dead − healthy).
  const double unlimited =
      static_cast<double>((cfg.residual_dead_mpa - est.filtered_residual_mpa()[0]) /
                          (cfg.residual_dead_mpa - cfg.residual_healthy_mpa));
  CHECK(static_cast<double>(rho.maxCoeff()) <= rate_limited + kRhoTolerance);
  CHECK(static_cast<double>(rho.maxCoeff()) < unlimited);
}
