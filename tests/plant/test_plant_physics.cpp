// The 22-state plant (model.md §3; plant/plant.hpp): equilibrium, locked struts, symmetry, spool
// lag, force signs, the no-reverse-flow option, and the corner lanes' bits.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "plant/plant.hpp"
#include "plant/small_angle.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::VehicleParams;
using sftc::plant::Plant;
using sftc::plant::PlantOptions;
using sftc::plant::RoadOptions;
using sftc::plant::small_angle_cos;
using sftc::plant::small_angle_sin;
using sftc::plant::State;
namespace ix = sftc::plant::ix;

constexpr double kStep_s = 1e-4;
constexpr int kOneSecond = 10000;  // RK4 steps of 1e-4 s
constexpr double kSupply_pa = kNominalVehicle.supply_pressure_pa;
constexpr double kOpenSpool_m = 1e-3;
// Double-precision comparisons of the same few operations done in a different order: 1e-12.
constexpr double kRoundingRel = 1e-12;

RoadOptions no_road() {
  RoadOptions r;
  r.enabled = false;
  return r;
}

RoadOptions paper_road(const VehicleParams& v) {
  RoadOptions r;
  r.set_kinematics(r.speed_mps, v.wheelbase_m());
  return r;
}

PlantOptions literal_plant() {
  PlantOptions o;
  o.step_s = kStep_s;
  return o;
}

/// (z_s − z_u) at corner i: the strut deflection (model.md §3).
double strut_deflection(const VehicleParams& v, const State& x, int i) {
  const auto c = static_cast<std::size_t>(i);
  const double zs = x[ix::kHeave] + v.lever_x_m(c) * small_angle_sin(x[ix::kPitch]) +
                    v.lever_y_m(c) * small_angle_sin(x[ix::kRoll]);
  return zs - x[ix::wheel_height(i)];
}

/// A left-right symmetric state: heave and pitch motion, no roll, equal left and right wheels.
State symmetric_state() {
  State x = State::Zero();
  x[ix::kHeave] = 0.012;
  x[ix::kHeaveRate] = -0.05;
  x[ix::kPitch] = 0.004;
  x[ix::kPitchRate] = 0.02;
  for (int side = 0; side < 2; ++side) {
    x[ix::wheel_height(0 + side)] = 0.003;
    x[ix::wheel_velocity(0 + side)] = 0.1;
    x[ix::pressure(0 + side)] = 1.5e6;
    x[ix::spool(0 + side)] = 2e-4;
    x[ix::wheel_height(2 + side)] = -0.002;
    x[ix::wheel_velocity(2 + side)] = -0.07;
    x[ix::pressure(2 + side)] = -8e5;
    x[ix::spool(2 + side)] = -1e-4;
  }
  return x;
}

}  // namespace

// Property: x(0) = 0 is the static equilibrium: with no road and u = 0 the state stays exactly 0.
TEST_CASE("Plant at rest with no road and closed spools stays exactly at rest", "[plant]") {
  Plant plant(kNominalVehicle, no_road(), literal_plant());
  for (int n = 0; n < kOneSecond; ++n) plant.step(Eigen::Vector4d::Zero());
  CHECK(plant.state() == State::Zero());
  CHECK(plant.time_s() == Approx(1.0).epsilon(kRoundingRel));
}

// Property: with the spool closed, Ṗ = −βP − αA_p·(ż_s − ż_u): a strut deflection rate v gives
// exactly the locked-strut force rate d(A_p P)/dt = −αA_p²·v.
TEST_CASE("Plant closed-spool pressure rate is the locked-strut stiffness times the strut rate",
          "[plant]") {
  constexpr double kWheelRate_mps = 0.1;  // wheel moving up: the strut compresses at 0.1 m/s
  Plant plant(kNominalVehicle, no_road(), literal_plant());
  State x = State::Zero();
  for (int i = 0; i < 4; ++i) x[ix::wheel_velocity(i)] = kWheelRate_mps;
  const State dx = plant.derivative(x, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero());
  const double area = kNominalVehicle.piston_area_m2;
  const double locked_stiffness = kNominalVehicle.alpha_n_per_m5 * area * area;  // ≈ 5.07e6 N/m
  for (int i = 0; i < 4; ++i) {
    CHECK(area * dx[ix::pressure(i)] ==
          Approx(locked_stiffness * kWheelRate_mps).epsilon(kRoundingRel));
  }
}

// Property: integrated over a 1 s road run with u = 0, every strut obeys the locked-strut law
// P + αA_p·(z_s − z_u) + β∫P = 0 (force A_p(P + β∫P) = −αA_p²·deflection). The residual comes
// from RK4 (O(h⁴)) and, mostly, from the trapezoid integral of the 47-69 Hz pressure in the leak
// term; measured 2.7e-8 of max|P| (0.41 Pa of 1.5e7 Pa), bound 1e-7.
TEST_CASE("Plant with closed spools on the road behaves as locked struts of stiffness alpha*Ap^2",
          "[plant]") {
  constexpr double kResidualRel = 1e-7;
  const VehicleParams& v = kNominalVehicle;
  Plant plant(v, paper_road(v), literal_plant());
  double leak_integral[4] = {0, 0, 0, 0};
  double worst_residual = 0, largest_pressure = 0;
  for (int n = 0; n < kOneSecond; ++n) {
    const State before = plant.state();
    plant.step(Eigen::Vector4d::Zero());
    const State& x = plant.state();
    for (int i = 0; i < 4; ++i) {
      leak_integral[i] += 0.5 * kStep_s * (before[ix::pressure(i)] + x[ix::pressure(i)]);
      const double residual = x[ix::pressure(i)] +
                              v.alpha_n_per_m5 * v.piston_area_m2 * strut_deflection(v, x, i) +
                              v.beta_per_s * leak_integral[i];
      worst_residual = std::max(worst_residual, std::abs(residual));
      largest_pressure = std::max(largest_pressure, std::abs(x[ix::pressure(i)]));
    }
  }
  CHECK(largest_pressure > kSupply_pa);  // the road run is not trivially small (model.md §9)
  CHECK(worst_residual <= kResidualRel * largest_pressure);
}

// Property: with equal left and right road heights on a symmetric state of the symmetric car
// (c = d, equal left/right parameters) the roll acceleration is exactly zero and each left corner
// evolves exactly as its right twin.
TEST_CASE("Plant derivative on a left-right symmetric road and state has exactly zero roll",
          "[plant]") {
  const Eigen::Vector4d road(0.02, 0.02, -0.01, -0.01);  // fr = fl, rr = rl
  const Eigen::Vector4d u(3e-4, 3e-4, -2e-4, -2e-4);
  Plant plant(kNominalVehicle, no_road(), literal_plant());
  const State dx = plant.derivative(symmetric_state(), u, road);
  CHECK(dx[ix::kRoll] == 0.0);
  CHECK(dx[ix::kRollRate] == 0.0);
  for (int k = 0; k < 4; ++k) {
    CHECK(dx[4 * 0 + k] == dx[4 * 1 + k]);  // fr == fl
    CHECK(dx[4 * 2 + k] == dx[4 * 3 + k]);  // rr == rl
  }
}

// Property: from a symmetric initial state with symmetric valve commands, 1 s of RK4 keeps the roll
// exactly zero (the car has c = d = 1.5 m and equal left/right parameters).
TEST_CASE("Plant driven symmetrically from a symmetric state never rolls", "[plant]") {
  const Eigen::Vector4d u(5e-4, 5e-4, -3e-4, -3e-4);
  Plant plant(kNominalVehicle, no_road(), literal_plant());
  plant.set_state(symmetric_state());
  for (int n = 0; n < kOneSecond; ++n) plant.step(u);
  CHECK(plant.state()[ix::kRoll] == 0.0);
  CHECK(plant.state()[ix::kRollRate] == 0.0);
  CHECK(plant.state()[ix::kPitch] != 0.0);  // the run did move the body
}

// Property: the spool follows its command as a first-order lag: x_v(τ) = (1 − e^{−1})·u.
// τ = 0.02 s is a whole number of steps; RK4's global error on this linear mode is ≈ 1e-12.
TEST_CASE("Plant spool reaches 1 - 1/e of a step command after one time constant", "[plant]") {
  constexpr double kTau_s = 0.02;
  constexpr int kStepsPerTau = 200;
  constexpr double kLagRel = 1e-9;
  VehicleParams v = kNominalVehicle;
  v.spool_tau_s = kTau_s;
  const Eigen::Vector4d u(1e-5, -2e-5, 3e-5, -4e-5);
  Plant plant(v, no_road(), literal_plant());
  for (int n = 0; n < kStepsPerTau; ++n) plant.step(u);
  for (int i = 0; i < 4; ++i) {
    CHECK(plant.state()[ix::spool(i)] == Approx((1.0 - std::exp(-1.0)) * u[i]).epsilon(kLagRel));
  }
}

// Property: a positive pressure at a front-right strut pushes the body up (z̈ = A_pP/M), raises
// the front (θ̈ > 0), lowers the left-raising roll (φ̈ < 0, right side up) and pushes the wheel down.
TEST_CASE("Plant positive front-right pressure lifts the body and pushes the wheel down",
          "[plant]") {
  constexpr double kPressure_pa = 1e6;
  const VehicleParams& v = kNominalVehicle;
  Plant plant(v, no_road(), literal_plant());
  State x = State::Zero();
  x[ix::pressure(0)] = kPressure_pa;
  const State dx = plant.derivative(x, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero());
  const double force = v.piston_area_m2 * kPressure_pa;
  CHECK(dx[ix::kHeaveRate] == Approx(force / v.body_mass_kg).epsilon(kRoundingRel));
  CHECK(dx[ix::kPitchRate] ==
        Approx(v.cg_to_front_m * force / v.pitch_inertia_kgm2).epsilon(kRoundingRel));
  CHECK(dx[ix::kRollRate] ==
        Approx(-v.cg_to_right_m * force / v.roll_inertia_kgm2).epsilon(kRoundingRel));
  CHECK(dx[ix::wheel_velocity(0)] == Approx(-force / v.unsprung_mass_kg[0]).epsilon(kRoundingRel));
}

// Property: a positive pressure at the rear-left strut lowers the front (θ̈ < 0) and raises the
// left side (φ̈ > 0).
TEST_CASE("Plant positive rear-left pressure pitches nose-down and rolls left side up", "[plant]") {
  constexpr double kPressure_pa = 1e6;
  const VehicleParams& v = kNominalVehicle;
  Plant plant(v, no_road(), literal_plant());
  State x = State::Zero();
  x[ix::pressure(3)] = kPressure_pa;
  const State dx = plant.derivative(x, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero());
  const double force = v.piston_area_m2 * kPressure_pa;
  CHECK(dx[ix::kHeaveRate] > 0);
  CHECK(dx[ix::kPitchRate] ==
        Approx(-v.cg_to_rear_m * force / v.pitch_inertia_kgm2).epsilon(kRoundingRel));
  CHECK(dx[ix::kRollRate] ==
        Approx(v.cg_to_left_m * force / v.roll_inertia_kgm2).epsilon(kRoundingRel));
  CHECK(dx[ix::wheel_velocity(3)] < 0);
}

// Property: the no-reverse-flow option (sqrt(max(P_s − sgn(x_v)P, 0))) changes Ṗ only where the
// literal law would reverse the flow, P_s − sgn(x_v)P < 0; there it stops the flow.
// Corners: fr P = 0.5 P_s, x_v > 0 (drop > 0); fl P = 1.5 P_s, x_v > 0 (drop < 0);
//          rr P = −1.5 P_s, x_v < 0 (drop < 0); rl P = 1.5 P_s, x_v < 0 (drop > 0).
TEST_CASE("Plant no-reverse-flow option differs from the literal law only when Ps - sgn(xv)P < 0",
          "[plant]") {
  const double pressure[4] = {0.5 * kSupply_pa, 1.5 * kSupply_pa, -1.5 * kSupply_pa,
                              1.5 * kSupply_pa};
  const double spool[4] = {kOpenSpool_m, kOpenSpool_m, -kOpenSpool_m, -kOpenSpool_m};
  State x = State::Zero();
  for (int i = 0; i < 4; ++i) {
    x[ix::pressure(i)] = pressure[i];
    x[ix::spool(i)] = spool[i];
  }
  PlantOptions no_reverse = literal_plant();
  no_reverse.reverse_flow = false;
  const Plant literal(kNominalVehicle, no_road(), literal_plant());
  const Plant clipped(kNominalVehicle, no_road(), no_reverse);
  const State dl = literal.derivative(x, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero());
  const State dc = clipped.derivative(x, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero());
  const double leak[4] = {
      -kNominalVehicle.beta_per_s * pressure[0], -kNominalVehicle.beta_per_s * pressure[1],
      -kNominalVehicle.beta_per_s * pressure[2], -kNominalVehicle.beta_per_s * pressure[3]};
  CHECK(dc[ix::pressure(0)] == dl[ix::pressure(0)]);
  CHECK(dc[ix::pressure(3)] == dl[ix::pressure(3)]);
  CHECK(dc[ix::pressure(1)] == leak[1]);  // flow stopped: only the leak remains
  CHECK(dc[ix::pressure(2)] == leak[2]);
  CHECK(dl[ix::pressure(1)] < leak[1]);  // literal law: flow out of the chamber (reversed)
  CHECK(dl[ix::pressure(2)] > leak[2]);
  for (int k = 0; k < sftc::plant::kStates; ++k) {
    if (k % 4 != 2 || k >= 16) CHECK(dc[k] == dl[k]);  // nothing else depends on the option
  }
}

// Property: y = [x3, x7, x11, x15, x17, x18, x19, x20, x21, x22] (model.md §2).
TEST_CASE("Plant outputs are the four pressures and the body pose and rates", "[plant]") {
  State x;
  for (int k = 0; k < sftc::plant::kStates; ++k) x[k] = static_cast<double>(k + 1);
  Plant plant(kNominalVehicle, no_road(), literal_plant());
  plant.set_state(x);
  sftc::plant::Outputs expected;
  expected << 3, 7, 11, 15, 17, 18, 19, 20, 21, 22;
  CHECK(plant.outputs() == expected);
}

namespace {

double sgn(double v) {
  return static_cast<double>((v > 0.0) - (v < 0.0));
}

/// model.md §3's ẋ one corner at a time, in the order of operations the plant has always used:
/// the reference that derivative(), with its corners side by side, must reproduce to the bit.
State derivative_by_corner(const VehicleParams& p, const PlantOptions& o,
                           const std::array<bool, 4>& bypass_open, const State& x,
                           const Eigen::Vector4d& u, const Eigen::Vector4d& zr) {
  const double sin_pitch = small_angle_sin(x[ix::kPitch]),
               cos_pitch = small_angle_cos(x[ix::kPitch]);
  const double sin_roll = small_angle_sin(x[ix::kRoll]), cos_roll = small_angle_cos(x[ix::kRoll]);
  const double alpha_area = p.alpha_n_per_m5 * p.piston_area_m2;
  const double alpha_bypass = p.alpha_n_per_m5 * o.bypass.conductance_m3_per_s_pa;
  State dx;
  double force_sum = 0.0, pitch_moment = 0.0, roll_moment = 0.0;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<std::size_t>(i);
    const double lx = p.lever_x_m(c), ly = p.lever_y_m(c);
    const double zu = x[ix::wheel_height(i)], vu = x[ix::wheel_velocity(i)];
    const double pressure = x[ix::pressure(i)], xv = x[ix::spool(i)];
    const double zs = x[ix::kHeave] + lx * sin_pitch + ly * sin_roll;
    const double vs =
        x[ix::kHeaveRate] + lx * cos_pitch * x[ix::kPitchRate] + ly * cos_roll * x[ix::kRollRate];
    double suspension = p.spring_n_per_m[c] * (zs - zu) + p.damper_ns_per_m[c] * (vs - vu);
    if (o.bump_stop.enabled) {
      const double excess = std::abs(zs - zu) - o.bump_stop.travel_limit_m;
      suspension +=
          excess > 0.0 ? std::copysign(o.bump_stop.stiffness_n_per_m * excess, zs - zu) : 0.0;
    }
    double tyre = p.tyre_n_per_m[c] * (zu - zr[i]);
    if (o.tyre_lift_off) tyre = std::min(tyre, p.static_tyre_load_n(c));
    dx[ix::wheel_height(i)] = vu;
    if (o.actuators_removed) {
      dx[ix::wheel_velocity(i)] = (suspension - tyre) / p.unsprung_mass_kg[c];
      dx[ix::pressure(i)] = 0.0;
      dx[ix::spool(i)] = 0.0;
      force_sum -= suspension;
      pitch_moment -= lx * suspension;
      roll_moment -= ly * suspension;
      continue;
    }
    const double drop = p.supply_pressure_pa - sgn(xv) * pressure;
    const double root =
        o.reverse_flow ? sgn(drop) * std::sqrt(std::abs(drop)) : std::sqrt(std::max(drop, 0.0));
    const double actuator = p.piston_area_m2 * pressure;
    dx[ix::wheel_velocity(i)] = (suspension - actuator - tyre) / p.unsprung_mass_kg[c];
    dx[ix::pressure(i)] =
        -p.beta_per_s * pressure - alpha_area * (vs - vu) + p.gamma_flow * root * xv;
    if (o.bypass.enabled && bypass_open[c]) dx[ix::pressure(i)] -= alpha_bypass * pressure;
    dx[ix::spool(i)] = (u[i] - xv) / p.spool_tau_s;
    const double body_force = actuator - suspension;
    force_sum += body_force;
    pitch_moment += lx * body_force;
    roll_moment += ly * body_force;
  }
  dx[ix::kHeave] = x[ix::kHeaveRate];
  dx[ix::kHeaveRate] = force_sum / p.body_mass_kg;
  dx[ix::kPitch] = x[ix::kPitchRate];
  dx[ix::kPitchRate] = cos_pitch * pitch_moment / p.pitch_inertia_kgm2;
  dx[ix::kRoll] = x[ix::kRollRate];
  dx[ix::kRollRate] = cos_roll * roll_moment / p.roll_inertia_kgm2;
  return dx;
}

bool same_bits(const State& a, const State& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

// Property: derivative() with its corners in SIMD lanes is, bit for bit, the per-corner scalar
// equations, under every plant option, on random states past the bump stops, lift-off and
// both flow directions (what keeps every trace unchanged by the vectorization).
TEST_CASE("Plant derivative with corners side by side gives the bits of one corner at a time",
          "[plant]") {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // Every per-corner value distinct, so a corner mapped to the wrong lane shows.
  VehicleParams v = kNominalVehicle;
  for (std::size_t c = 0; c < 4; ++c) {
    const double k = 1.0 + 0.07 * static_cast<double>(c + 1);
    v.spring_n_per_m[c] *= k;
    v.damper_ns_per_m[c] *= 2.0 - k;
    v.tyre_n_per_m[c] *= k * k;
    v.unsprung_mass_kg[c] *= 1.0 / k;
  }
  v.cg_to_left_m *= 1.13;
  v.cg_to_rear_m *= 0.91;
  int compared = 0;
  for (int variant = 0; variant < 32; ++variant) {
    PlantOptions o = literal_plant();
    o.reverse_flow = (variant & 1) != 0;
    o.bump_stop.enabled = (variant & 2) != 0;
    o.tyre_lift_off = (variant & 4) != 0;
    o.actuators_removed = (variant & 8) != 0;
    o.bypass.enabled = (variant & 16) != 0;
    Plant plant(v, no_road(), o);
    for (int trial = 0; trial < 200; ++trial) {
      State x;
      for (int i = 0; i < 4; ++i) {
        x[ix::wheel_height(i)] = 0.12 * unit(rng);  // beyond the 0.08 m stroke at times
        x[ix::wheel_velocity(i)] = 2.0 * unit(rng);
        x[ix::pressure(i)] = 1.5 * kSupply_pa * unit(rng);  // P_s − sgn(x_v)·P of both signs
        x[ix::spool(i)] = trial % 7 == 0 ? 0.0 : 2e-3 * unit(rng);
      }
      x[ix::kHeave] = 0.1 * unit(rng);
      x[ix::kHeaveRate] = unit(rng);
      x[ix::kPitch] = 0.1 * unit(rng);
      x[ix::kPitchRate] = unit(rng);
      x[ix::kRoll] = 0.1 * unit(rng);
      x[ix::kRollRate] = unit(rng);
      const Eigen::Vector4d u(2e-3 * unit(rng), 2e-3 * unit(rng), 2e-3 * unit(rng),
                              trial % 3 == 0 ? 0.0 : 2e-3 * unit(rng));
      const Eigen::Vector4d zr(0.1 * unit(rng), 0.1 * unit(rng), 0.1 * unit(rng),
                               trial % 4 == 0 ? 0.0 : 0.1 * unit(rng));
      const std::array<bool, 4> open{trial % 2 == 0, trial % 3 == 0, false, trial % 5 == 0};
      plant.set_bypass_open(open);
      const State lanes = plant.derivative(x, u, zr);
      const State scalar = derivative_by_corner(v, o, open, x, u, zr);
      CHECK(same_bits(lanes, scalar));
      ++compared;
    }
  }
  CHECK(compared == 32 * 200);
}
