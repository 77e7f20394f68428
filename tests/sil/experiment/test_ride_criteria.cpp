// Ride criteria (sil/ride_criteria.hpp): ISO 2631-1 Wk, a_w and VDV at the CG and the seat, tyre
// load, travel and power.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "experiment/ride_criteria.hpp"
#include "experiment/simulation.hpp"

namespace {

using sftc::sil::RideCriteria;
using sftc::sil::RideSample;
using sftc::sil::WkFilter;

constexpr double kPi = 3.14159265358979323846;

struct TableRow {
  double frequency_hz, wk;
};
// ISO 2631-1:1997 Wk at one-third-octave centres (reference/ride-evaluation.md), ×1000 rounded.
constexpr TableRow kWkTable[] = {{0.5, 0.418},  {1.0, 0.482},  {2.0, 0.531}, {4.0, 0.967},
                                 {5.0, 1.039},  {6.3, 1.054},  {8.0, 1.036}, {10.0, 0.988},
                                 {16.0, 0.768}, {31.5, 0.405}, {63.0, 0.186}};
constexpr double kTableRounding = 0.005;  // three digits of the table
// Measured: ≤ 0.7 % at 1 kHz (bilinear warping near 63 Hz), ≤ 0.1 % at 10 kHz; ±2 % ≈ ±0.17 dB.
constexpr double kDiscreteTolerance = 0.02;

RideSample heave_sample(double accel_mps2) {
  RideSample s;
  s.body_accel = {accel_mps2, 0.0, 0.0};
  s.corners.tyre_force_n = Eigen::Vector4d::Constant(4000.0);
  s.corners.static_tyre_load_n = Eigen::Vector4d::Constant(4000.0);
  s.corners.deflection_m.setZero();
  s.corners.valve_flow_m3ps.setZero();
  s.corners.actuator_force_n.setZero();
  return s;
}

/// RMS of the Wk-filtered unit sine over whole periods after a settling time, times √2.
double measured_gain(double frequency_hz, double dt_s) {
  WkFilter wk(dt_s);
  const double settle_s = 10.0, measure_s = std::max(4.0, 40.0 / frequency_hz);
  const auto steps = static_cast<long>(std::llround((settle_s + measure_s) / dt_s));
  double sq = 0.0;
  long counted = 0;
  for (long n = 0; n < steps; ++n) {
    const double t = static_cast<double>(n) * dt_s;
    const double y = wk.step(std::sin(2.0 * kPi * frequency_hz * t));
    if (t >= settle_s) {
      sq += y * y;
      ++counted;
    }
  }
  return std::sqrt(2.0 * sq / static_cast<double>(counted));
}

}  // namespace

// Property: the analog definition reproduces the standard's table to its three digits.
TEST_CASE("Wk analog definition reproduces ISO 2631-1's table", "[ride][wk]") {
  for (const TableRow& row : kWkTable) {
    INFO(row.frequency_hz << " Hz");
    CHECK(WkFilter::analog_gain(row.frequency_hz) == Approx(row.wk).epsilon(kTableRounding));
  }
}

// Property: sines through the discrete filter at 1 kHz and 10 kHz come out with the table's gain
// within ±2 %, and the filter's own frequency response agrees with the measurement.
TEST_CASE("Wk discrete filter passes sines with ISO 2631-1's weighting factors", "[ride][wk]") {
  for (const double dt_s : {1e-3, 1e-4}) {
    const WkFilter wk(dt_s);
    for (const TableRow& row : kWkTable) {
      INFO(row.frequency_hz << " Hz at dt " << dt_s << " s");
      const double measured = measured_gain(row.frequency_hz, dt_s);
      CHECK(measured == Approx(row.wk).epsilon(kDiscreteTolerance));
      CHECK(measured == Approx(wk.discrete_gain(row.frequency_hz)).epsilon(1e-3));
    }
  }
}

// Property: a_w at the CG of a steady heave sine is |Wk(f)|·A/√2, and its VDV is
// (3/8·(|Wk|A)⁴·T)^¼ (start-up transient: 2 %).
TEST_CASE("Ride criteria a_w and VDV of a heave sine follow Wk", "[ride]") {
  constexpr double kDt_s = 1e-3, kF_hz = 5.0, kA_mps2 = 2.0, kT_s = 60.0;
  RideCriteria criteria;
  for (int n = 0; n < static_cast<int>(kT_s / kDt_s); ++n) {
    criteria.add(heave_sample(kA_mps2 * std::sin(2.0 * kPi * kF_hz * n * kDt_s)), kDt_s);
  }
  const auto r = criteria.results();
  const double amplitude = WkFilter(kDt_s).discrete_gain(kF_hz) * kA_mps2;
  CHECK(r.duration_s == Approx(kT_s));
  CHECK(r.wk_rms_cg_mps2 == Approx(amplitude / std::sqrt(2.0)).epsilon(0.02));
  CHECK(r.vdv_cg_m_s175 ==
        Approx(std::pow(0.375 * std::pow(amplitude, 4) * kT_s, 0.25)).epsilon(0.02));
  CHECK(r.wk_rms_seat_mps2 == r.wk_rms_cg_mps2);  // seat at the CG by default
}

// Property: the seat point sees z̈ + x·θ̈ + y·φ̈; pure pitch gives nothing at the CG.
TEST_CASE("Ride criteria seat acceleration adds pitch and roll with the lever arms", "[ride]") {
  constexpr double kDt_s = 1e-3, kF_hz = 4.0, kA_radps2 = 1.0, kX_m = 0.8, kY_m = 0.4;
  sftc::sil::RideCriteriaOptions options;
  options.seat_x_m = kX_m;
  options.seat_y_m = kY_m;
  RideCriteria criteria(options);
  for (int n = 0; n < 40000; ++n) {
    RideSample s = heave_sample(0.0);
    const double a = kA_radps2 * std::sin(2.0 * kPi * kF_hz * n * kDt_s);
    s.body_accel = {0.0, a, a};
    criteria.add(s, kDt_s);
  }
  const auto r = criteria.results();
  CHECK(r.wk_rms_cg_mps2 == 0.0);
  CHECK(r.wk_rms_seat_mps2 ==
        Approx(WkFilter(kDt_s).discrete_gain(kF_hz) * (kX_m + kY_m) * kA_radps2 / std::sqrt(2.0))
            .epsilon(0.02));
}

// Property: tyre load, lift-off time, travel, power and force statistics of known samples.
TEST_CASE("Ride criteria tyre load, travel and power of known samples", "[ride]") {
  constexpr double kDt_s = 1e-3, kStatic_n = 4000.0, kSupply_pa = 1e7, kFlow_m3ps = 1e-4;
  RideCriteria criteria;
  for (int n = 0; n < 1000; ++n) {
    RideSample s = heave_sample(0.0);
    const bool lifted = n % 4 == 0;  // a quarter of the time the fr tyre carries nothing
    s.corners.tyre_force_n[0] = lifted ? 0.0 : kStatic_n;
    s.corners.deflection_m[1] = n % 2 == 0 ? 0.03 : -0.03;
    s.corners.valve_flow_m3ps[2] = n < 500 ? kFlow_m3ps : -kFlow_m3ps;
    s.corners.actuator_force_n[3] = 1000.0;
    s.supply_pressure_pa = kSupply_pa;
    s.bump_stop_contacts = {0, 3, 0, 0};
    criteria.add(s, kDt_s);
  }
  const auto r = criteria.results();
  CHECK(r.lift_off_fraction[0] == Approx(0.25));
  CHECK(r.lift_off_fraction[1] == 0.0);
  CHECK(r.dtl_peak[0] == Approx(1.0));
  CHECK(r.dtl_rms[0] == Approx(0.5));
  CHECK(r.travel_rms_m[1] == Approx(0.03));
  CHECK(r.travel_peak_m[1] == Approx(0.03));
  CHECK(r.power_mean_w == Approx(kSupply_pa * kFlow_m3ps));
  CHECK(r.power_peak_w == Approx(kSupply_pa * kFlow_m3ps));
  CHECK(r.actuator_force_rms_n[3] == Approx(1000.0));
  CHECK(r.bump_stop_contacts[1] == 3);
}

// Property: the Wk filters are designed for one sample period; another one is refused.
TEST_CASE("Ride criteria refuse a change of sample period", "[ride]") {
  RideCriteria criteria;
  criteria.add(heave_sample(0.0), 1e-3);
  CHECK_THROWS_AS(criteria.add(heave_sample(0.0), 2e-3), std::invalid_argument);
}

// Property: the flat list names every criterion once: 7 scalars, 7 per-corner quantities and their
// 7 worst-corner summaries.
TEST_CASE("Ride criteria flat list has unique unit-suffixed names", "[ride]") {
  const auto flat = sftc::sil::flatten(sftc::sil::RideResults{});
  std::set<std::string> names;
  for (const auto& [name, value] : flat) names.insert(name);
  CHECK(flat.size() == 7 + 7 * 4 + 7);
  CHECK(names.count("dtl_rms_max") == 1);
  CHECK(names.size() == flat.size());
  CHECK(names.count("wk_rms_seat_mps2") == 1);
  CHECK(names.count("dtl_rms_rl") == 1);
}

// Property: the conventional car on an ISO road draws no hydraulic power and has no actuator
// force, but moves (the criteria see the road).
TEST_CASE("Ride criteria of the conventional car on an ISO road", "[ride]") {
  sftc::plant::RoadOptions road;
  road.type = sftc::plant::RoadType::kIso8608;
  road.set_kinematics(20.0, 3.1);
  sftc::plant::PlantOptions options;
  options.actuators_removed = true;
  options.tyre_lift_off = true;
  sftc::plant::Plant plant(sftc::kNominalVehicle, road, options);
  RideCriteria criteria;
  for (int n = 0; n < 20000; ++n) {
    plant.step(Eigen::Vector4d::Constant(1e-3));
    if (n % 10 == 0) criteria.add(sftc::sil::ride_sample(plant), 1e-3);
  }
  const auto r = criteria.results();
  CHECK(r.power_peak_w == 0.0);
  CHECK(r.actuator_force_rms_n[0] == 0.0);
  CHECK(r.wk_rms_cg_mps2 > 0.05);
  CHECK(r.dtl_rms[0] > 0.01);
  CHECK(r.travel_rms_m[0] > 1e-3);
}

// Property: a ride sample built from the plant's trace row of now (road and body acceleration
// evaluated once for both) is the very sample the plant gives on its own, bit for bit.
TEST_CASE("A ride sample from the trace row equals the plant's own", "[ride]") {
  sftc::plant::RoadOptions road;
  road.type = sftc::plant::RoadType::kIso8608;
  road.set_kinematics(20.0, 3.1);
  sftc::plant::PlantOptions options;
  options.bump_stop.enabled = true;
  sftc::plant::Plant plant(sftc::kNominalVehicle, road, options);
  const sftc::sil::ControlSample control;
  for (int n = 0; n < 3000; ++n) {
    plant.step(Eigen::Vector4d::Constant(2e-3 * std::sin(0.01 * n)));
    if (n % 10 != 0) continue;
    const auto row = sftc::sil::trace_row(plant.time_s(), plant, Eigen::Vector4d::Zero(),
                                          Eigen::Vector4d::Ones(), control);
    const RideSample own = sftc::sil::ride_sample(plant);
    const RideSample from_row = sftc::sil::ride_sample(plant, row);
    for (int i = 0; i < 3; ++i) REQUIRE(from_row.body_accel[i] == own.body_accel[i]);
    for (int i = 0; i < 4; ++i) {
      REQUIRE(from_row.corners.tyre_force_n[i] == own.corners.tyre_force_n[i]);
      REQUIRE(from_row.corners.deflection_m[i] == own.corners.deflection_m[i]);
      REQUIRE(row.road_m[static_cast<std::size_t>(i)] == plant.road().heights(plant.time_s())[i]);
    }
  }
}
