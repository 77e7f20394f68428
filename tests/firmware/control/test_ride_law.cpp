// Ride law for real roads (control/ride_law.hpp, README "Ride control"): the strut- and
// wheel-velocity estimate from the pressure equation, the skyhook's follow band, the groundhook.
#include <catch2/catch.hpp>
#include <cmath>

#include "control/ride_law.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::fw::Real;
using sftc::fw::RideDemand;
using sftc::fw::RideGains;
using sftc::fw::RideLaw;
using sftc::fw::Vec3;
using sftc::fw::Vec4;

constexpr Real kPeriod_s = Real(1e-3);
constexpr double kStrutVelocity_mps = 0.05;
// A spool opening whose flow roughly balances αA_p·v at zero pressure, so P stays well inside
// ±P_s over the test: γ√P_s·x = αA_p·v.
constexpr double kSpool_m = 1.5e-4;
constexpr int kSubsteps = 100;  // plant integration steps per control period (explicit Euler)

/// One corner's pressure equation (model.md §3) with the spool lag, integrated finely between
/// the samples the ride law sees; all four corners move alike.
struct PressureCorner {
  double pressure_pa = 0.0;
  double spool_m = 0.0;
  void advance(double command_m, double strut_velocity_mps, double period_s) {
    const auto& v = kNominalVehicle;
    const double h = period_s / kSubsteps;
    for (int k = 0; k < kSubsteps; ++k) {
      const double drop = v.supply_pressure_pa - (spool_m >= 0 ? pressure_pa : -pressure_pa);
      const double flow = v.gamma_flow * std::copysign(std::sqrt(std::abs(drop)), drop) * spool_m;
      pressure_pa += h * (-v.beta_per_s * pressure_pa -
                          v.alpha_n_per_m5 * v.piston_area_m2 * strut_velocity_mps + flow);
      spool_m += h * (command_m - spool_m) / v.spool_tau_s;
    }
  }
};

RideGains gains_with(Real skyhook_per_s, Real groundhook_ns_per_m) {
  RideGains g;
  g.enabled = true;
  g.skyhook_per_s = Vec3::Constant(skyhook_per_s);
  g.groundhook_ns_per_m = groundhook_ns_per_m;
  g.damper_cancel_ns_per_m = Real(0);
  return g;
}

}  // namespace

TEST_CASE("ride law recovers the strut velocity from the measured pressure and the spool model") {
  // Property: with the strut moving at v and the spool driven by known commands, the estimate
  // (Ṗ = −βP − αA_p·v + γ√ΔP·x_v solved for v) converges to v; the body at rest puts the wheel
  // velocity at −v.
  RideLaw law(gains_with(Real(0), Real(0)), kNominalVehicle, kPeriod_s);
  PressureCorner corner;
  const Vec4 command = Vec4::Constant(Real(kSpool_m));
  Vec4 last_command = Vec4::Zero();
  for (int k = 0; k < 200; ++k) {
    law.step(Vec3::Zero(), Vec3::Zero(), Vec4::Constant(Real(corner.pressure_pa)), last_command);
    corner.advance(kSpool_m, kStrutVelocity_mps, static_cast<double>(kPeriod_s));
    last_command = command;
  }
  REQUIRE(std::abs(corner.pressure_pa) < 0.5 * kNominalVehicle.supply_pressure_pa);
  // Mid-interval pressure and spool against the fine integration: well under 1 % of v.
  for (int i = 0; i < 4; ++i) {
    CHECK(law.strut_velocity_mps()[i] == Approx(kStrutVelocity_mps).epsilon(0.01));
    CHECK(law.wheel_velocity_mps()[i] == Approx(-kStrutVelocity_mps).epsilon(0.01));
  }
}

TEST_CASE("ride law skyhook opposes a change of body rate and lets a steady one go") {
  // Property: a body-rate step first meets −I·k·ẋ; held for many follow time constants (a steady
  // climb on a long wave) the skyhook force decays to nothing, so the body follows the road.
  const RideGains g = gains_with(Real(4), Real(0));
  RideLaw law(g, kNominalVehicle, kPeriod_s);
  const Vec3 rate(Real(0.1), Real(0.02), Real(-0.03));
  law.step(Vec3::Zero(), Vec3::Zero(), Vec4::Zero(), Vec4::Zero());
  const RideDemand first = law.step(Vec3::Zero(), rate, Vec4::Zero(), Vec4::Zero());
  const Vec3 inertia(Real(kNominalVehicle.body_mass_kg), Real(kNominalVehicle.pitch_inertia_kgm2),
                     Real(kNominalVehicle.roll_inertia_kgm2));
  const Real first_share = Real(1) - kPeriod_s / (g.body_follow_s + kPeriod_s);
  for (int a = 0; a < 3; ++a) {
    CHECK(first.body_force[a] ==
          Approx(-inertia[a] * g.skyhook_per_s[a] * rate[a] * first_share).epsilon(1e-4));
  }
  RideDemand later;
  const int steps = static_cast<int>(10 * g.body_follow_s / kPeriod_s);
  for (int k = 0; k < steps; ++k) later = law.step(Vec3::Zero(), rate, Vec4::Zero(), Vec4::Zero());
  // e^{−10} of the first force, with float rounding of the low-pass as the floor.
  CHECK(later.body_force.cwiseAbs().maxCoeff() <
        Real(1e-3) * first.body_force.cwiseAbs().maxCoeff());
}

TEST_CASE("ride law groundhook pushes a rising wheel down and ignores the body's own motion") {
  // Property: with the body at rest, a wheel moving up (strut compressing, v < 0) gets a wheel
  // force F = c_g·ż_u > 0 in the actuator's sign (up on the body, down on the wheel), per corner.
  RideLaw law(gains_with(Real(0), Real(1000)), kNominalVehicle, kPeriod_s);
  PressureCorner corner;
  Vec4 last_command = Vec4::Zero();
  RideDemand d;
  for (int k = 0; k < 5; ++k) {
    d = law.step(Vec3::Zero(), Vec3::Zero(), Vec4::Constant(Real(corner.pressure_pa)),
                 last_command);
    corner.advance(0.0, -kStrutVelocity_mps, static_cast<double>(kPeriod_s));
  }
  for (int i = 0; i < 4; ++i) CHECK(d.wheel_force_n[i] > Real(0));
  CHECK(d.body_force.isZero());
}
