// The derivative a corner loop uses (control/rate_estimator.hpp): backward difference or Levant.
#include <catch2/catch.hpp>

#include "control/rate_estimator.hpp"

namespace {

using sftc::fw::DerivativeSource;
using sftc::fw::DifferentiatorGains;
using sftc::fw::RateEstimator;
using sftc::fw::Real;

constexpr Real kPeriod_s = Real(1e-3);
// One float division of O(1) numbers: a few ulp.
constexpr double kRel = 1e-6;

}  // namespace

// Property: the backward difference returns 0 on the first sample, then (f_k − f_{k−1})/T.
TEST_CASE("Rate estimator backward difference is zero first, then the difference quotient",
          "[rate_estimator]") {
  RateEstimator est(DerivativeSource::kBackwardDifference, DifferentiatorGains{});
  CHECK(est.update(Real(2.0), kPeriod_s) == Real(0));
  CHECK(static_cast<double>(est.update(Real(2.5), kPeriod_s)) == Approx(500.0).epsilon(kRel));
  CHECK(static_cast<double>(est.update(Real(2.25), kPeriod_s)) == Approx(-250.0).epsilon(kRel));
}

// Property: reset() forgets the previous sample: the next rate is 0 again (no jump from old data).
TEST_CASE("Rate estimator reset makes the next rate zero", "[rate_estimator]") {
  const DerivativeSource source =
      GENERATE(DerivativeSource::kBackwardDifference, DerivativeSource::kLevant);
  RateEstimator est(source, DifferentiatorGains{});
  est.update(Real(1.0), kPeriod_s);
  est.update(Real(4.0), kPeriod_s);
  est.reset();
  CHECK(est.update(Real(-3.0), kPeriod_s) == Real(0));
}
