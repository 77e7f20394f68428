// Plant options of issue 10 (plant/plant.hpp): the conventional car, bump stops, tyre lift-off.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "plant/plant.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::VehicleParams;
using sftc::plant::Plant;
using sftc::plant::PlantOptions;
using sftc::plant::RoadOptions;
using sftc::plant::State;
namespace ix = sftc::plant::ix;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSpoolCmd_m = 5e-3;
constexpr double kNudge_m = 1e-4;  // either side of a threshold

RoadOptions flat() {
  RoadOptions r;
  r.enabled = false;
  return r;
}

PlantOptions conventional() {
  PlantOptions o;
  o.actuators_removed = true;
  return o;
}

/// Heave decoupled from pitch and roll: a = b, c = d, equal corners.
VehicleParams symmetric_vehicle() {
  VehicleParams v = kNominalVehicle;
  v.cg_to_front_m = v.cg_to_rear_m = 1.55;
  for (std::size_t i = 0; i < 4; ++i) {
    v.spring_n_per_m[i] = 36500.0;
    v.damper_ns_per_m[i] = 1050.0;
  }
  return v;
}

}  // namespace

// Property: without actuators the car at rest on a flat road stays exactly at rest, whatever the
// valve command (the locked car would too; an actuator that still acted would not).
TEST_CASE("Conventional car on a flat road stays at rest whatever the valve command",
          "[plant][conventional]") {
  Plant plant(kNominalVehicle, flat(), conventional());
  for (int n = 0; n < 5000; ++n) plant.step(Eigen::Vector4d::Constant(kSpoolCmd_m));
  CHECK(plant.state() == State::Zero());
  CHECK(plant.corner_signals().actuator_force_n == Eigen::Vector4d::Zero());
}

// Property: with actuators removed the motion does not depend on valve commands or pressures.
TEST_CASE("Conventional car ignores valve commands and pressures", "[plant][conventional]") {
  State x0 = State::Zero();
  x0[ix::kHeave] = 0.02;
  x0[ix::kRollRate] = 0.1;
  Plant a(kNominalVehicle, flat(), conventional()), b(kNominalVehicle, flat(), conventional());
  State with_pressure = x0;
  with_pressure[ix::pressure(0)] = 5e6;
  a.set_state(x0);
  b.set_state(with_pressure);
  for (int n = 0; n < 2000; ++n) {
    a.step(Eigen::Vector4d::Zero());
    b.step(Eigen::Vector4d::Constant(kSpoolCmd_m));
  }
  State b_mech = b.state();
  b_mech[ix::pressure(0)] = 0.0;
  CHECK(a.state() == b_mech);
}

// Property: the free decay of the conventional car's heave has the damped frequency and decay rate
// of the 2-DOF heave model from 4·k_s, 4·c_s, M, 4·m_u, 4·k_u (1 % frequency, 3 % decay rate).
TEST_CASE("Conventional car heave mode has the frequency and damping of k_s, c_s and the masses",
          "[plant][conventional]") {
  const VehicleParams v = symmetric_vehicle();
  const double ks = 4.0 * v.spring_n_per_m[0], cs = 4.0 * v.damper_ns_per_m[0];
  const double ku = 4.0 * v.tyre_n_per_m[0], mu = 4.0 * v.unsprung_mass_kg[0];
  const double m = v.body_mass_kg;
  Eigen::Matrix4d a;  // [z, ż, z_u, ż_u]
  a << 0, 1, 0, 0, -ks / m, -cs / m, ks / m, cs / m, 0, 0, 0, 1, ks / mu, cs / mu, -(ks + ku) / mu,
      -cs / mu;
  const Eigen::Vector4cd eig = Eigen::EigenSolver<Eigen::Matrix4d>(a).eigenvalues();
  std::complex<double> body{0.0, 1e9};  // the slower of the two oscillating pairs
  for (int i = 0; i < 4; ++i) {
    if (eig[i].imag() > 0.0 && std::abs(eig[i]) < std::abs(body)) body = eig[i];
  }

  Plant plant(v, flat(), conventional());
  State x0 = State::Zero();
  x0[ix::kHeave] = 0.02;
  plant.set_state(x0);
  // Upward zero crossings and the peaks between them, after the wheel mode has died out (t > 1 s).
  std::vector<double> crossings_s, peaks_m;
  double previous = x0[ix::kHeave], peak = 0.0;
  for (int n = 0; n < 60000; ++n) {
    plant.step(Eigen::Vector4d::Zero());
    const double z = plant.state()[ix::kHeave];
    if (plant.time_s() > 1.0) {
      peak = std::max(peak, z);
      if (previous < 0.0 && z >= 0.0) {
        crossings_s.push_back(plant.time_s() - 1e-4 * z / (z - previous));
        if (crossings_s.size() > 1) peaks_m.push_back(peak);
        peak = 0.0;
      }
    }
    previous = z;
  }
  REQUIRE(peaks_m.size() >= 3);
  const double period_s =
      (crossings_s.back() - crossings_s.front()) / static_cast<double>(crossings_s.size() - 1);
  const double decay_per_s = std::log(peaks_m.front() / peaks_m.back()) /
                             (period_s * static_cast<double>(peaks_m.size() - 1));
  CHECK(2.0 * kPi / period_s == Approx(body.imag()).epsilon(0.01));
  CHECK(decay_per_s == Approx(-body.real()).epsilon(0.03));
  // ride-evaluation.md: about 1.5 Hz for these values (its ζ ≈ 0.14 is c/(2√(k·m)) on a rigid
  // tyre; with the tyre's compliance the 2-DOF body mode has ζ ≈ 0.11).
  CHECK(std::abs(body) / (2.0 * kPi) == Approx(1.5).epsilon(0.1));
}

// Property: the static tyre loads carry the whole car, M·g + Σm_u·g, front more than rear (b > a).
TEST_CASE("Static tyre loads split the car's weight by the lever arms", "[plant][tyre]") {
  const Plant plant(kNominalVehicle, flat());
  const Eigen::Vector4d& load = plant.static_tyre_load_n();
  const double total = (kNominalVehicle.body_mass_kg + 4.0 * 59.0) * sftc::plant::kGravity_mps2;
  CHECK(load.sum() == Approx(total).epsilon(1e-12));
  CHECK(load[0] == Approx((1500.0 * 1.7 / 3.1 / 2.0 + 59.0) * sftc::plant::kGravity_mps2));
  CHECK(load[0] > load[2]);
}

// Property: with lift-off the tyre force is linear until the wheel is F_static/k_u above the road,
// then zero (the wheel's acceleration loses k_u·Δz − F_static); without, the linear tyre pulls.
TEST_CASE("Tyre lift-off clips the tyre force at zero beyond the static deflection",
          "[plant][tyre]") {
  PlantOptions lift;
  lift.tyre_lift_off = true;
  const Plant linear(kNominalVehicle, flat()), lifting(kNominalVehicle, flat(), lift);
  const double threshold_m = lifting.static_tyre_load_n()[0] / kNominalVehicle.tyre_n_per_m[0];
  const Eigen::Vector4d u = Eigen::Vector4d::Zero(), road = Eigen::Vector4d::Zero();
  State below = State::Zero(), above = State::Zero();
  below[ix::wheel_height(0)] = threshold_m - kNudge_m;
  above[ix::wheel_height(0)] = threshold_m + kNudge_m;
  const int acc = ix::wheel_velocity(0);
  CHECK(lifting.derivative(below, u, road)[acc] == linear.derivative(below, u, road)[acc]);
  const double pull_n =
      kNominalVehicle.tyre_n_per_m[0] * (threshold_m + kNudge_m) - lifting.static_tyre_load_n()[0];
  CHECK(lifting.derivative(above, u, road)[acc] - linear.derivative(above, u, road)[acc] ==
        Approx(pull_n / kNominalVehicle.unsprung_mass_kg[0]).epsilon(1e-9));
  Plant l = lifting, n = linear;
  l.set_state(above);
  n.set_state(above);
  CHECK(l.corner_signals().tyre_force_n[0] == 0.0);
  CHECK(n.corner_signals().tyre_force_n[0] < 0.0);
  l.set_state(below);
  CHECK(l.corner_signals().tyre_force_n[0] > 0.0);
}

// Property: the bump stop adds k_bs·(|δ| − limit) beyond the travel limit, in both directions, and
// nothing inside it.
TEST_CASE("Bump stop acts beyond the travel limit only", "[plant][bump-stop]") {
  PlantOptions stop;
  stop.bump_stop.enabled = true;
  const Plant free(kNominalVehicle, flat()), stopped(kNominalVehicle, flat(), stop);
  const double limit = stop.bump_stop.travel_limit_m, k_bs = stop.bump_stop.stiffness_n_per_m;
  const Eigen::Vector4d u = Eigen::Vector4d::Zero(), road = Eigen::Vector4d::Zero();
  const int acc = ix::wheel_velocity(0);
  for (const double sign : {1.0, -1.0}) {
    State inside = State::Zero(), beyond = State::Zero();
    inside[ix::wheel_height(0)] = -sign * (limit - kNudge_m);  // δ = z_s − z_u = ±(limit − ε)
    beyond[ix::wheel_height(0)] = -sign * (limit + kNudge_m);
    CHECK(stopped.derivative(inside, u, road)[acc] == free.derivative(inside, u, road)[acc]);
    CHECK(stopped.derivative(beyond, u, road)[acc] - free.derivative(beyond, u, road)[acc] ==
          Approx(sign * k_bs * kNudge_m / kNominalVehicle.unsprung_mass_kg[0]).epsilon(1e-6));
    CHECK(stopped.derivative(beyond, u, road)[ix::kHeaveRate] -
              free.derivative(beyond, u, road)[ix::kHeaveRate] ==
          Approx(-sign * k_bs * kNudge_m / kNominalVehicle.body_mass_kg).epsilon(1e-6));
  }
}

// Property: contacts count entries into the stop per corner, not steps spent on it.
TEST_CASE("Bump stop counts entries into contact per corner", "[plant][bump-stop]") {
  PlantOptions stop;
  stop.bump_stop.enabled = true;
  Plant plant(kNominalVehicle, flat(), stop);
  State beyond = State::Zero();
  beyond[ix::wheel_height(0)] = -(stop.bump_stop.travel_limit_m + 0.01);
  plant.set_state(beyond);
  for (int n = 0; n < 3; ++n) plant.step(Eigen::Vector4d::Zero());
  CHECK(plant.bump_stop_contacts()[0] == 1);
  CHECK(plant.bump_stop_contacts()[1] == 0);
  plant.set_state(State::Zero());
  plant.step(Eigen::Vector4d::Zero());
  plant.set_state(beyond);
  plant.step(Eigen::Vector4d::Zero());
  CHECK(plant.bump_stop_contacts()[0] == 2);
}

// Property: an open bypass adds exactly −α·G_b·P to the pressure rate (the laminar orifice across
// the piston) and nothing else; a closed one, or a bypass command to a plant without the option,
// leaves every derivative bit-identical to the paper's plant.
TEST_CASE(
    "Bypass valve open leaks the load pressure through its conductance, closed changes nothing",
    "[plant][bypass]") {
  constexpr double kPressure_pa = 2e6;
  State x = State::Zero();
  for (int i = 0; i < 4; ++i) {
    x[ix::pressure(i)] = kPressure_pa;
    x[ix::wheel_velocity(i)] = 0.1;
  }
  const Eigen::Vector4d u = Eigen::Vector4d::Constant(1e-3);
  const Plant paper(kNominalVehicle, flat());
  PlantOptions with_bypass;
  with_bypass.bypass.enabled = true;
  Plant bypass(kNominalVehicle, flat(), with_bypass);
  const State reference = paper.derivative(x, u, Eigen::Vector4d::Zero());
  CHECK(bypass.derivative(x, u, Eigen::Vector4d::Zero()) == reference);  // fitted, closed

  Plant ignoring(kNominalVehicle, flat());
  ignoring.set_bypass_open({true, true, true, true});
  CHECK(ignoring.derivative(x, u, Eigen::Vector4d::Zero()) == reference);  // no valve fitted

  bypass.set_bypass_open({false, true, false, false});  // fl only
  const State open = bypass.derivative(x, u, Eigen::Vector4d::Zero());
  const double leak =
      kNominalVehicle.alpha_n_per_m5 * with_bypass.bypass.conductance_m3_per_s_pa * kPressure_pa;
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) {
      const int j = 4 * i + k;
      const double expected = (i == 1 && j == ix::pressure(1)) ? reference[j] - leak : reference[j];
      CHECK(open[j] == Approx(expected).epsilon(1e-12));
    }
  }
}

// Property: with every bypass open and the spools closed the strut is a damper c_b = A_p²/G_b in
// parallel with k_s and c_s: released from a heave offset, the symmetric car's body follows the
// conventional car with dampers c_s + c_b to within 2 % of the offset over 2 s (the Maxwell
// corner k_h/c_b ≈ 14.5 kHz is far above the body and wheel modes), and the step integrates the
// bypass pole (h·α·G_b ≈ 9, beyond RK4's 2.785) stably: finite, and decayed as far as the
// equivalent car (less damped than with the old c_b = 281, so the bound is relative to it) to
// within 5 % of the offset.
TEST_CASE("Bypass open makes the strut the conventional spring and damper plus c_b",
          "[plant][bypass]") {
  const VehicleParams v = symmetric_vehicle();
  PlantOptions with_bypass;
  with_bypass.bypass.enabled = true;
  const double area = v.piston_area_m2;
  const double c_b = area * area / with_bypass.bypass.conductance_m3_per_s_pa;
  CHECK(c_b == Approx(56.1).epsilon(0.01));  // the documented value (plant.hpp)
  VehicleParams conventional_equivalent = v;
  for (std::size_t i = 0; i < 4; ++i) conventional_equivalent.damper_ns_per_m[i] += c_b;

  // The same initial heave on both cars; compare the body's heave over 2 s.
  constexpr double kHeave_m = 0.01;
  Plant bypassed(v, flat(), with_bypass);
  bypassed.set_bypass_open({true, true, true, true});
  Plant reference(conventional_equivalent, flat(), conventional());
  State x0 = State::Zero();
  x0[ix::kHeave] = kHeave_m;
  bypassed.set_state(x0);
  reference.set_state(x0);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    bypassed.step(Eigen::Vector4d::Zero());
    reference.step(Eigen::Vector4d::Zero());
    REQUIRE(bypassed.state().allFinite());
    worst = std::max(worst, std::abs(bypassed.state()[ix::kHeave] - reference.state()[ix::kHeave]));
  }
  // The Maxwell spring adds a phase lag of order ω·c_b/k_h ≈ 1e-3 at the body mode: 2 % bound.
  CHECK(worst <= 0.02 * kHeave_m);
  CHECK(std::abs(bypassed.state()[ix::kHeave]) <
        0.05 * kHeave_m + std::abs(reference.state()[ix::kHeave]));
}

// Property: while a bypass is open the plant integrates its leak exactly, so the 0.1 ms step
// follows a 0.5 µs step (h·α·G_b = 0.45, where RK4 is accurate) to 1e-4 of each state's range (the
// 0.1 ms RK4's own error on the closed corners' pressures is 1.5e-5, the bound's margin) for a
// conductance 30× beyond RK4's stability limit at 0.1 ms, with a spool driving the pressure, a
// road under the wheels and one corner open; a classic RK4 at 0.1 ms would diverge there.
TEST_CASE(
    "Open bypass is integrated exactly: the 0.1 ms step matches a 0.5 us step far beyond RK4 "
    "stability",
    "[plant][bypass]") {
  PlantOptions coarse;
  coarse.bypass.enabled = true;
  coarse.bypass.conductance_m3_per_s_pa = 2e-8;  // h·α·G_b ≈ 91 at 0.1 ms
  PlantOptions fine = coarse;
  fine.step_s = 5e-7;
  const RoadOptions road;  // the paper's road
  Plant a(kNominalVehicle, road, coarse), b(kNominalVehicle, road, fine);
  for (Plant* p : {&a, &b}) p->set_bypass_open({true, false, false, false});  // fr only
  const Eigen::Vector4d u(2e-4, -2e-4, 1e-4, 1e-4);
  State worst_error = State::Zero(), scale = State::Constant(1e-12);
  for (int n = 0; n < 5000; ++n) {  // 0.5 s
    a.step(u);
    for (int k = 0; k < 200; ++k) b.step(u);
    REQUIRE(a.state().allFinite());
    worst_error = worst_error.cwiseMax((a.state() - b.state()).cwiseAbs());
    scale = scale.cwiseMax(b.state().cwiseAbs());
  }
  for (Eigen::Index j = 0; j < worst_error.size(); ++j) {
    INFO("state " << j);
    CHECK(worst_error[j] <= 1e-4 * scale[j]);
  }
}
