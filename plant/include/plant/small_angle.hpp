#pragma once
// sin and cos of the body's pitch and roll. These angles stay within a few degrees, and glibc's
// sin and sincos spend most of their time saving and restoring the rounding mode; the plant
// called them 24 times a step (a quarter of a campaign's CPU). Below kSmallAngleRad a Taylor
// series is evaluated with the leading term added last, so the result is within one unit in the
// last place of libm's; beyond it, and for NaN, libm's. Up to kTinyAngleRad (where a car's body
// spends its life) two terms fewer suffice.
#include <cmath>

namespace sftc::plant {

/// The largest |x| [rad] the series serve (14.3°).
inline constexpr double kSmallAngleRad = 0.25;
/// The largest |x| [rad] the short series serve (3.6°).
inline constexpr double kTinyAngleRad = 0.0625;

/// The series' coefficients: (−1)ᵏ/(2k+1)! for sin, (−1)ᵏ/(2k)! for cos.
namespace small_angle_terms {
inline constexpr double kSin3 = -1.0 / 6.0, kSin5 = 1.0 / 120.0, kSin7 = -1.0 / 5040.0,
                        kSin9 = 1.0 / 362880.0, kSin11 = -1.0 / 39916800.0,
                        kSin13 = 1.0 / 6227020800.0;
inline constexpr double kCos2 = -0.5, kCos4 = 1.0 / 24.0, kCos6 = -1.0 / 720.0,
                        kCos8 = 1.0 / 40320.0, kCos10 = -1.0 / 3628800.0,
                        kCos12 = 1.0 / 479001600.0;
}  // namespace small_angle_terms

/// sin(x), to within one ulp of std::sin.
inline double small_angle_sin(double x) {
  using namespace small_angle_terms;
  const double a = std::abs(x);
  if (!(a <= kSmallAngleRad)) return std::sin(x);
  if (a < 0x1p-26) return x;  // x³/6 is below half an ulp of x (and ±0 keeps its sign)
  const double x2 = x * x;
  // x·x²·P(x²) is at most 1.1 % of x, so its rounding is far below x's ulp. The first omitted
  // term (1/11! on the short range, 1/15! beyond) is below 1e-19 of x. Each range nests its own
  // Horner form (the long one is not the short one extended: that would change its bits).
  const double tail = a <= kTinyAngleRad
                          ? x2 * (kSin7 + x2 * kSin9)
                          : x2 * (kSin7 + x2 * (kSin9 + x2 * (kSin11 + x2 * kSin13)));
  const double p = kSin3 + x2 * (kSin5 + tail);
  return x + x * x2 * p;
}

/// cos(x), to within one ulp of std::cos.
inline double small_angle_cos(double x) {
  using namespace small_angle_terms;
  const double a = std::abs(x);
  if (!(a <= kSmallAngleRad)) return std::cos(x);
  const double x2 = x * x;
  // The correction is at most 3.2 % of 1; the first omitted term (1/10! on the short range,
  // 1/14! beyond) is below 1e-18.
  const double tail = a <= kTinyAngleRad ? x2 * kCos8 : x2 * (kCos8 + x2 * (kCos10 + x2 * kCos12));
  const double p = kCos2 + x2 * (kCos4 + x2 * (kCos6 + tail));
  return 1.0 + x2 * p;
}

}  // namespace sftc::plant
