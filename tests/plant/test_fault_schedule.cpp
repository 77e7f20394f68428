// Actuator effectiveness schedules ρ_j(t) (model.md §8.4; plant/fault_schedule.hpp).
#include <catch2/catch.hpp>

#include "plant/fault_schedule.hpp"

namespace {

using sftc::plant::FaultSchedule;
using sftc::plant::PiecewiseLinear;

constexpr int kFr = 0, kFl = 1, kRr = 2, kRl = 3;
// Linear interpolation between knots in double: a few ulp of 1.
constexpr double kRhoTolerance = 1e-12;

}  // namespace

// Property: the §8.4 synchronous schedule takes its stated values at the sample times
// ρ_fr(1.5) = 0.55, ρ_fl(2.5) = 0, ρ_fl(3) = 1, ρ_rr(3) = 0.5, ρ_rl(2) = 0, ρ_rl(4) = 1.
TEST_CASE("Synchronous fault schedule matches model.md 8.4 at the sample times", "[faults]") {
  const FaultSchedule s = FaultSchedule::synchronous();
  CHECK(s.rho(1.5)[kFr] == Approx(0.55).margin(kRhoTolerance));
  CHECK(s.rho(2.5)[kFl] == Approx(0.0).margin(kRhoTolerance));
  CHECK(s.rho(3.0)[kFl] == 1.0);
  CHECK(s.rho(3.0)[kRr] == Approx(0.5).margin(kRhoTolerance));
  CHECK(s.rho(2.0)[kRl] == 0.0);
  CHECK(s.rho(4.0)[kRl] == 1.0);
}

// Property: the pieces of §8.4 as formulas: ρ_fr = 0.9t − 1.7 on [2, 3), ρ_fl = −t + 2 on [1, 2),
// ρ_rr = 0.5t − 1 on [3, 4).
TEST_CASE("Synchronous fault schedule ramps follow the model.md 8.4 formulas", "[faults]") {
  const FaultSchedule s = FaultSchedule::synchronous();
  CHECK(s.rho(2.5)[kFr] == Approx(0.9 * 2.5 - 1.7).margin(kRhoTolerance));
  CHECK(s.rho(1.25)[kFl] == Approx(-1.25 + 2.0).margin(kRhoTolerance));
  CHECK(s.rho(3.5)[kRr] == Approx(0.5 * 3.5 - 1.0).margin(kRhoTolerance));
  CHECK(s.rho(3.0)[kRl] == 0.0);
}

// Property: before the first fault (t = 0.5 s) and after the last (t = 5 s) every corner is
// healthy.
TEST_CASE("Synchronous fault schedule is healthy at 0.5 s and at 5 s", "[faults]") {
  const FaultSchedule s = FaultSchedule::synchronous();
  CHECK(s.rho(0.5) == Eigen::Vector4d::Ones());
  CHECK(s.rho(5.0) == Eigen::Vector4d::Ones());
  CHECK(s.any_fault());
}

// Property: a dead corner receives zero input for the whole run; the other three are healthy.
TEST_CASE("Dead-corner schedule zeroes one actuator for the whole run", "[faults]") {
  const int corner = GENERATE(kFr, kFl, kRr, kRl);
  const FaultSchedule s = FaultSchedule::dead_corner(static_cast<std::size_t>(corner));
  Eigen::Vector4d expected = Eigen::Vector4d::Ones();
  expected[corner] = 0.0;
  CHECK(s.rho(0.0) == expected);
  CHECK(s.rho(4.2) == expected);
  CHECK(s.rho(10.0) == expected);
  CHECK(s.any_fault());
}

// Property: the default schedule is healthy everywhere and reports no fault.
TEST_CASE("Healthy fault schedule is one everywhere", "[faults]") {
  const FaultSchedule s = FaultSchedule::healthy();
  CHECK(s.rho(0.0) == Eigen::Vector4d::Ones());
  CHECK(s.rho(7.5) == Eigen::Vector4d::Ones());
  CHECK_FALSE(s.any_fault());
}

// Property: a piecewise-linear function is constant outside its knots, linear between them, and
// at a jump (two knots at one time) takes the later value.
TEST_CASE(
    "Piecewise-linear effectiveness holds its ends, interpolates, and jumps to the later value",
    "[faults]") {
  const PiecewiseLinear f({{1.0, 0.2}, {3.0, 0.6}, {3.0, 1.0}});
  CHECK(f(0.0) == 0.2);
  CHECK(f(2.0) == Approx(0.4).margin(kRhoTolerance));
  CHECK(f(3.0) == 1.0);
  CHECK(f(9.0) == 1.0);
}
