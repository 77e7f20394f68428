// The bypass latch (control/bypass_latch.hpp): which corners are declared dead and bypassed.
#include <catch2/catch.hpp>

#include "control/bypass_latch.hpp"

namespace {

using sftc::fw::BypassLatch;
using sftc::fw::FaultHandling;
using sftc::fw::Real;
using sftc::fw::Vec4;

constexpr Real kPeriod_s = Real(1e-3);
const Vec4 kHealthy = Vec4::Ones();
const Vec4 kFrontRightDead(Real(0.1), Real(1), Real(1), Real(1));
const Vec4 kFrontRightAndRearLeftWeak(Real(0.1), Real(1), Real(1), Real(0.3));

/// Periods that cover `seconds`, with two to spare for the rounding of the float sum of periods.
long periods(Real seconds) {
  return static_cast<long>(seconds / kPeriod_s) + 2;
}

}  // namespace

// Property: the first corner whose ρ̂ falls below bypass_below is latched open in that period and
// stays open when its ρ̂ recovers.
TEST_CASE("Bypass latch opens the first weak corner at once and keeps it open",
          "[controller][bypass]") {
  const FaultHandling cfg;
  BypassLatch latch;
  latch.update(kHealthy, cfg, kPeriod_s);
  CHECK_FALSE(latch.open()[0]);
  CHECK(latch.update(kFrontRightDead, cfg, kPeriod_s)[0]);
  CHECK_FALSE(latch.open()[3]);
  CHECK(latch.update(kHealthy, cfg, kPeriod_s)[0]);
}

// Property: with a bypass already open, a second corner weak for less than bypass_confirm_s is not
// bypassed (a switching transient), while one weak for bypass_confirm_s is.
TEST_CASE("Bypass latch opens a further corner only after it stays weak for the confirmation time",
          "[controller][bypass]") {
  const FaultHandling cfg;
  REQUIRE(cfg.bypass_confirm_s > Real(10) * kPeriod_s);
  BypassLatch latch;
  latch.update(kFrontRightDead, cfg, kPeriod_s);
  const long confirm = periods(cfg.bypass_confirm_s);
  SECTION("a dip shorter than the confirmation time") {
    for (long k = 0; k < confirm - 4; ++k) latch.update(kFrontRightAndRearLeftWeak, cfg, kPeriod_s);
    latch.update(kFrontRightDead, cfg, kPeriod_s);  // rear left recovers: the count restarts
    for (long k = 0; k < confirm - 4; ++k) latch.update(kFrontRightAndRearLeftWeak, cfg, kPeriod_s);
    CHECK_FALSE(latch.open()[3]);
  }
  SECTION("weak for the confirmation time") {
    for (long k = 0; k < confirm; ++k) latch.update(kFrontRightAndRearLeftWeak, cfg, kPeriod_s);
    CHECK(latch.open()[3]);
  }
}

// Property: corners that fall below bypass_below in the same period while none is open are each a
// first bypass and open at once (no confirmation between them).
TEST_CASE("Bypass latch opens corners that fall in the same period together",
          "[controller][bypass]") {
  const FaultHandling cfg;
  BypassLatch latch;
  const auto& open = latch.update(kFrontRightAndRearLeftWeak, cfg, kPeriod_s);
  CHECK(open[0]);
  CHECK(open[3]);
  CHECK_FALSE(open[1]);
  CHECK_FALSE(open[2]);
}
