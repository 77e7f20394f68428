// Ride law for real roads (control/ride_law.hpp, README "Ride control"): the strut- and
// wheel-velocity estimate from the pressure equation, the skyhook's follow band, the groundhook.
#include <algorithm>
#include <array>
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

namespace {

/// A wheel under a body held still, on a sinusoidal road, with its strut's pressure equation and
/// spool lag integrated finely (model.md §3): the true tyre load against the ride law's estimate.
struct WheelCorner {
  std::size_t corner = 0;
  double wheel_m = 0.0, wheel_mps = 0.0, pressure_pa = 0.0, spool_m = 0.0;
  double tyre_load_n = 0.0;  ///< F_static + k_u·(z_r − z_u) at the end of the last advance
  void advance(double command_m, double t0_s, double period_s, double static_n) {
    const auto& v = kNominalVehicle;
    const double h = period_s / kSubsteps;
    for (int k = 0; k < kSubsteps; ++k) {
      const double road_m = kRoad_m * std::sin(kRoadRad_per_s * (t0_s + k * h));
      const double strut_mps = -wheel_mps;  // body still: ż_s − ż_u = −ż_u
      const double suspension_n =
          v.spring_n_per_m[corner] * -wheel_m + v.damper_ns_per_m[corner] * strut_mps;
      const double tyre_n = v.tyre_n_per_m[corner] * (road_m - wheel_m);
      const double drop = v.supply_pressure_pa - (spool_m >= 0 ? pressure_pa : -pressure_pa);
      const double flow = v.gamma_flow * std::copysign(std::sqrt(std::abs(drop)), drop) * spool_m;
      const double accel =
          (suspension_n - v.piston_area_m2 * pressure_pa + tyre_n) / v.unsprung_mass_kg[corner];
      pressure_pa += h * (-v.beta_per_s * pressure_pa -
                          v.alpha_n_per_m5 * v.piston_area_m2 * strut_mps + flow);
      spool_m += h * (command_m - spool_m) / v.spool_tau_s;
      wheel_m += h * wheel_mps;
      wheel_mps += h * accel;
    }
    const double road_m = kRoad_m * std::sin(kRoadRad_per_s * (t0_s + period_s));
    tyre_load_n = static_n + v.tyre_n_per_m[corner] * (road_m - wheel_m);
  }
  static constexpr double kRoad_m = 0.005;
  static constexpr double kRoadRad_per_s = 2.0 * 3.14159265358979 * 8.0;  // near wheel hop
};

}  // namespace

TEST_CASE("ride law estimates each tyre's load from the wheel's force balance") {
  // Property: with the body still and the wheel driven by an 8 Hz road through its tyre, the
  // estimate F_static + m_u·z̈_u − (k_s·Δ + c_s·v̂) + A_p·P (no road height used) follows the true
  // tyre load within 5 % of its swing (the backward differences lag half a period: 2.5 % at 8 Hz).
  RideGains g = gains_with(Real(0), Real(0));
  g.tyre_load_filter_s = Real(0);  // the raw estimate; the filter only adds its own known lag
  RideLaw law(g, kNominalVehicle, kPeriod_s);
  std::array<WheelCorner, 4> corners;
  for (std::size_t i = 0; i < 4; ++i) corners[i].corner = i;
  // A pressure regulator toward 0 so the strut moves (a closed spool would lock it).
  constexpr double kRegulator_m_per_pa = 2e-10;
  Vec4 last_command = Vec4::Zero();
  double worst_error_n = 0.0, swing_n = 0.0;
  const int steps = 3000;
  for (int k = 0; k < steps; ++k) {
    Vec4 pressure;
    for (std::size_t i = 0; i < 4; ++i)
      pressure[static_cast<Eigen::Index>(i)] = Real(corners[i].pressure_pa);
    law.step(Vec3::Zero(), Vec3::Zero(), pressure, last_command);
    if (k >= steps / 2) {  // after the deflection integral's leak (1 s) has settled
      for (std::size_t i = 0; i < 4; ++i) {
        const auto c = static_cast<Eigen::Index>(i);
        worst_error_n = std::max(worst_error_n, std::abs(static_cast<double>(law.tyre_load_n()[c]) -
                                                         corners[i].tyre_load_n));
        swing_n = std::max(swing_n, std::abs(corners[i].tyre_load_n -
                                             static_cast<double>(law.static_tyre_load_n()[c])));
      }
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      last_command[c] = Real(-kRegulator_m_per_pa * corners[i].pressure_pa);
      corners[i].advance(static_cast<double>(last_command[c]), k * static_cast<double>(kPeriod_s),
                         static_cast<double>(kPeriod_s),
                         static_cast<double>(law.static_tyre_load_n()[c]));
    }
  }
  INFO("worst error " << worst_error_n << " N of a swing of " << swing_n << " N");
  REQUIRE(swing_n > 100.0);  // the road really loads the tyre
  CHECK(worst_error_n < 0.05 * swing_n);
}
