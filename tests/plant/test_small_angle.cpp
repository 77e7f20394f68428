// The body-angle sin and cos against libm: within one ulp on the series' range, libm's own
// result beyond it and for NaN, and exact at zero.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "plant/small_angle.hpp"

using sftc::plant::kSmallAngleRad;
using sftc::plant::kTinyAngleRad;
using sftc::plant::small_angle_cos;
using sftc::plant::small_angle_sin;

namespace {
/// The distance in units in the last place between two finite doubles of the same sign.
std::int64_t ulps_apart(double a, double b) {
  std::int64_t ia = 0, ib = 0;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return ia > ib ? ia - ib : ib - ia;
}
}  // namespace

TEST_CASE("Small-angle sin and cos are within one ulp of libm on their range", "[small_angle]") {
  // Property: on |x| <= kSmallAngleRad no result differs from std::sin/std::cos by more than one
  // ulp, and on the angles a car's body reaches (|x| <= 0.05) almost none differ at all.
  std::mt19937_64 rng(20261218);
  for (const double range : {1e-9, 1e-3, 0.05, kSmallAngleRad}) {
    std::uniform_real_distribution<double> angle(-range, range);
    int differ = 0;
    constexpr int kSamples = 200000;
    for (int k = 0; k < kSamples; ++k) {
      const double x = angle(rng);
      const std::int64_t ds = ulps_apart(small_angle_sin(x), std::sin(x));
      const std::int64_t dc = ulps_apart(small_angle_cos(x), std::cos(x));
      REQUIRE(ds <= 1);
      REQUIRE(dc <= 1);
      differ += static_cast<int>(ds != 0) + static_cast<int>(dc != 0);
    }
    INFO("range " << range << ": " << differ << " of " << 2 * kSamples << " differ by one ulp");
    if (range <= 1e-3) {
      CHECK(differ == 0);  // both exact there
    } else {
      CHECK(differ <= (range <= 0.05 ? kSamples / 1000 : kSamples / 20));
    }
  }
  // The ends of both series and of the x shortcut, their neighbours, both sides.
  for (const double edge : {kSmallAngleRad, kTinyAngleRad, 0x1p-26}) {
    for (const double x : {edge, std::nextafter(edge, 0.0), std::nextafter(edge, 1.0)}) {
      for (const double signed_x : {x, -x}) {
        CHECK(ulps_apart(small_angle_sin(signed_x), std::sin(signed_x)) <= 1);
        CHECK(ulps_apart(small_angle_cos(signed_x), std::cos(signed_x)) <= 1);
      }
    }
  }
}

TEST_CASE("Small-angle sin and cos are libm's beyond their range and exact at zero",
          "[small_angle]") {
  // Property: outside the series' range (a body that rolled over, NaN, infinities) the results
  // are std::sin/std::cos bit for bit; sin(±0) keeps the zero's sign and cos(0) is 1.
  for (const double x : {std::nextafter(kSmallAngleRad, 1.0), -0.3, 1.0, -3.0, 100.0}) {
    CHECK(small_angle_sin(x) == std::sin(x));
    CHECK(small_angle_cos(x) == std::cos(x));
  }
  CHECK(std::isnan(small_angle_sin(std::numeric_limits<double>::quiet_NaN())));
  CHECK(std::isnan(small_angle_cos(std::numeric_limits<double>::infinity())));
  CHECK(small_angle_sin(0.0) == 0.0);
  CHECK_FALSE(std::signbit(small_angle_sin(0.0)));
  CHECK(std::signbit(small_angle_sin(-0.0)));
  CHECK(small_angle_cos(0.0) == 1.0);
  CHECK(small_angle_cos(-0.0) == 1.0);
}
