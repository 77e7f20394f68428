// Adaptive PID per corner (paper (26)-(43), adaptation (40); control/adaptive_pid.hpp), in the
// positive-gain form e = P_d − P, θ̇ = +Γ S φ, with the anti-windup and projection guards.
#include <algorithm>
#include <catch2/catch.hpp>

#include "control/adaptive_pid.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::fw::AdaptivePid;
using sftc::fw::ApidGains;
using sftc::fw::CornerSignals;
using sftc::fw::Guards;
using sftc::fw::Real;
using sftc::fw::SpoolCommand;
using sftc::fw::ValveModel;
using sftc::fw::Vec3;

constexpr Real kPeriod_s = Real(1e-3);
constexpr Real kSpoolLimit_m = Real(0.010);
// 1 MPa error: ū = k_p0·e ≈ 1.3e4 MPa/s → u ≈ 2.6 mm, inside the 10 mm limit.
constexpr Real kModerateError_mpa = Real(1.0);
// 100 MPa error: u ≈ 0.26 m, far beyond the limit — the command saturates.
constexpr Real kHugeError_mpa = Real(100.0);
// Long enough for the integral (0.001 MPa·s per step at 1 MPa) to pass the 0.05 MPa·s bound.
constexpr int kLongRun = 5000;

ValveModel nominal_valve(Real spool_limit_m) {
  return ValveModel{Real(kNominalVehicle.supply_pressure_pa) / sftc::fw::kPaPerMPa,
                    Real(kNominalVehicle.gamma_flow), spool_limit_m};
}

CornerSignals constant_error(Real error_mpa, Real error_rate_mpa_per_s = 0) {
  CornerSignals s;
  s.ref_mpa = error_mpa;
  s.meas_mpa = 0;
  s.ref_rate_mpa_per_s = error_rate_mpa_per_s;
  s.meas_rate_mpa_per_s = 0;
  return s;
}

/// The model.md §9b "B2" set, spelled out so that retuning the defaults does not move these tests.
ApidGains b2_gains() {
  ApidGains g;
  g.kp0_per_s = Real(13210.0);
  g.ki0_per_s2 = Real(3.466e4);
  g.kd0 = Real(13.78);
  g.lambda_per_s = Real(11.42);
  g.adapt_rate = Vec3(Real(0.945), Real(6.64e4), Real(1.9e-4));
  g.gain_floor = Real(0.5);
  g.gain_ceiling = Real(2.08);
  g.integral_limit_mpa_s = Real(0.05);
  g.flow_floor = Real(0.04);
  g.loop_gain_max = Real(1.0);  // the margin-seeking gain off: the paper's loop
  return g;
}

/// B2 with the margin-seeking loop gain on (the product's settings of it).
ApidGains loop_gain_gains() {
  ApidGains g = b2_gains();
  g.loop_gain_max = Real(1.8);
  g.loop_gain_rise_per_s = Real(1.0);
  g.ringing_filter_s = Real(0.1);
  g.ringing_share = Real(0.9);
  g.ringing_back_off = Real(0.8);
  g.ringing_refractory_s = Real(0.2);
  g.loop_gain_min = Real(0.5);
  return g;
}

/// B2 with fast adaptation so the projection box is reached within kLongRun periods.
ApidGains fast_adaptation_gains() {
  ApidGains g = b2_gains();
  g.adapt_rate = Vec3(Real(1e4), Real(1e8), Real(10));
  return g;
}

}  // namespace

// Property: a pressure below its reference (e > 0) opens the valve towards supply (u > 0).
TEST_CASE("Adaptive PID turns a positive pressure error into a positive spool command", "[apid]") {
  AdaptivePid pid(b2_gains(), Guards{}, nominal_valve(kSpoolLimit_m));
  const SpoolCommand cmd = pid.step(constant_error(kModerateError_mpa), kPeriod_s, true);
  CHECK(cmd.spool_m > 0);
}

// Property: with anti-windup on, |∫e| never exceeds the configured bound, even unsaturated.
TEST_CASE("Adaptive PID integral is clamped at its limit under anti-windup", "[apid]") {
  AdaptivePid pid(b2_gains(), Guards{}, nominal_valve(0));  // no spool limit: never saturated
  for (int k = 0; k < kLongRun; ++k) pid.step(constant_error(kModerateError_mpa), kPeriod_s, false);
  CHECK(pid.integral_mpa_s() == b2_gains().integral_limit_mpa_s);
}

// Property: conditional integration — while the command is saturated in the direction of e, the
// integral does not move.
TEST_CASE("Adaptive PID stops integrating while saturated in the direction of the error",
          "[apid]") {
  AdaptivePid pid(b2_gains(), Guards{}, nominal_valve(kSpoolLimit_m));
  SpoolCommand cmd;
  for (int k = 0; k < kLongRun; ++k)
    cmd = pid.step(constant_error(kHugeError_mpa), kPeriod_s, false);
  CHECK(cmd.saturated);
  CHECK(cmd.spool_m == kSpoolLimit_m);
  CHECK(pid.integral_mpa_s() == Real(0));
}

// Property: saturation against the error (the D term drives u opposite to e) does not freeze the
// integral: it is not winding up.
TEST_CASE("Adaptive PID keeps integrating while saturated against the error", "[apid]") {
  constexpr Real kSmallError_mpa = Real(0.01);
  constexpr Real kFallingError_mpa_per_s = Real(-1e5);  // k_d·ė ≈ −1.4e6 MPa/s: saturates negative
  AdaptivePid pid(b2_gains(), Guards{}, nominal_valve(kSpoolLimit_m));
  const SpoolCommand cmd =
      pid.step(constant_error(kSmallError_mpa, kFallingError_mpa_per_s), kPeriod_s, false);
  CHECK(cmd.saturated);
  CHECK(cmd.spool_m == -kSpoolLimit_m);
  CHECK(pid.integral_mpa_s() == Approx(kSmallError_mpa * kPeriod_s));
}

// Property: with anti-windup off the integral grows without bound under a constant error.
TEST_CASE("Adaptive PID integral is unbounded with anti-windup off", "[apid]") {
  Guards guards;
  guards.anti_windup = false;
  AdaptivePid pid(b2_gains(), guards, nominal_valve(0));
  for (int k = 0; k < kLongRun; ++k) pid.step(constant_error(kModerateError_mpa), kPeriod_s, false);
  CHECK(pid.integral_mpa_s() > b2_gains().integral_limit_mpa_s);
}

// Property: projection keeps every adapted gain in [floor·θ0, ceiling·θ0] under a long constant
// error; here S < 0 drives k_p to its floor while S·ė > 0 drives k_d to its ceiling.
TEST_CASE("Adaptive PID gains stay in the projection box under a long constant error", "[apid]") {
  constexpr Real kFallingError_mpa_per_s = Real(-50.0);  // S = ė + λe < 0 with e = 1 MPa
  const ApidGains g = fast_adaptation_gains();
  AdaptivePid pid(g, Guards{}, nominal_valve(0));
  for (int k = 0; k < kLongRun; ++k) {
    pid.step(constant_error(kModerateError_mpa, kFallingError_mpa_per_s), kPeriod_s, true);
  }
  const Vec3 theta0(g.kp0_per_s, g.ki0_per_s2, g.kd0);
  const Vec3& theta = pid.gains();
  CHECK((theta.array() >= (g.gain_floor * theta0).array()).all());
  CHECK((theta.array() <= (g.gain_ceiling * theta0).array()).all());
  CHECK(theta[0] == g.gain_floor * theta0[0]);
  CHECK(theta[2] == g.gain_ceiling * theta0[2]);
}

// Property: the projection box's ceiling is gain_ceiling while every corner is healthy
// (fault_blend 0) and fault_gain_ceiling with a dead corner (fault_blend 1): the same error that
// drives k_d up stops it at θ0 in the first case and at fault_gain_ceiling·θ0 in the second.
TEST_CASE("Adaptive PID ceiling moves from the healthy to the fault bound with the fault blend",
          "[apid]") {
  constexpr Real kFallingError_mpa_per_s = Real(-50.0);  // S·ė > 0: k_d adapts upwards
  ApidGains g = fast_adaptation_gains();
  g.gain_ceiling = Real(1.0);
  g.fault_gain_ceiling = Real(2.08);
  AdaptivePid healthy(g, Guards{}, nominal_valve(0));
  AdaptivePid faulty(g, Guards{}, nominal_valve(0));
  for (int k = 0; k < kLongRun; ++k) {
    const CornerSignals s = constant_error(kModerateError_mpa, kFallingError_mpa_per_s);
    healthy.step(s, kPeriod_s, true, Real(0));
    faulty.step(s, kPeriod_s, true, Real(1));
  }
  CHECK(healthy.gains()[2] == g.gain_ceiling * g.kd0);
  // 1 + 1·(2.08 − 1) in float need not round to 2.08f: within float rounding.
  CHECK(faulty.gains()[2] == Approx(g.fault_gain_ceiling * g.kd0));
}

// Property: with adaptation switched off (adapt = false) the gains stay exactly at θ0.
TEST_CASE("Adaptive PID gains do not move with adaptation off", "[apid]") {
  const ApidGains g = fast_adaptation_gains();
  AdaptivePid pid(g, Guards{}, nominal_valve(0));
  for (int k = 0; k < kLongRun; ++k) pid.step(constant_error(kModerateError_mpa), kPeriod_s, false);
  CHECK(pid.gains() == Vec3(g.kp0_per_s, g.ki0_per_s2, g.kd0));
}

// Property: adaptation is frozen while the command is saturated (anti-windup on).
TEST_CASE("Adaptive PID gains do not move while the spool is saturated", "[apid]") {
  const ApidGains g = fast_adaptation_gains();
  AdaptivePid pid(g, Guards{}, nominal_valve(kSpoolLimit_m));
  for (int k = 0; k < kLongRun; ++k) pid.step(constant_error(kHugeError_mpa), kPeriod_s, true);
  CHECK(pid.gains() == Vec3(g.kp0_per_s, g.ki0_per_s2, g.kd0));
}

// Property: reset() returns the gains to θ0 and the integral to 0.
TEST_CASE("Adaptive PID reset restores the initial gains and a zero integral", "[apid]") {
  const ApidGains g = fast_adaptation_gains();
  AdaptivePid pid(g, Guards{}, nominal_valve(0));
  for (int k = 0; k < kLongRun; ++k) pid.step(constant_error(kModerateError_mpa), kPeriod_s, true);
  pid.reset();
  CHECK(pid.gains() == Vec3(g.kp0_per_s, g.ki0_per_s2, g.kd0));
  CHECK(pid.integral_mpa_s() == Real(0));
}

// Property: on a smooth command the loop gain g rises from 1 at its rate up to its ceiling, and
// the spool command is g times the plain loop's (the valve inversion is linear in ū here).
TEST_CASE("Adaptive PID loop gain rises at its rate to its ceiling on a smooth command",
          "[apid][loop-gain]") {
  const ApidGains g = loop_gain_gains();
  AdaptivePid plain(b2_gains(), Guards{}, nominal_valve(0));
  AdaptivePid seeking(g, Guards{}, nominal_valve(0));
  const CornerSignals s = constant_error(Real(0.1));
  Real g_before = Real(1);
  for (int k = 1; k <= 3000; ++k) {
    const Real plain_m = plain.step(s, kPeriod_s, false).spool_m;
    const Real seeking_m = seeking.step(s, kPeriod_s, false).spool_m;
    REQUIRE(seeking_m == Approx(g_before * plain_m).epsilon(1e-5));  // g of the last period
    g_before = seeking.loop_gain();
    if (k == 500) CHECK(seeking.loop_gain() == Approx(1.5).epsilon(1e-4));
  }
  CHECK(seeking.loop_gain() == g.loop_gain_max);
}

// Property: a command that rings (alternating sign each period, as a loop past its margin does)
// backs g off below 1 but not below its floor, and its ceiling stays backed off once the command
// is smooth again.
TEST_CASE("Adaptive PID loop gain backs off on a ringing command and keeps the lower ceiling",
          "[apid][loop-gain]") {
  AdaptivePid pid(loop_gain_gains(), Guards{}, nominal_valve(kSpoolLimit_m));
  Real g_peak = Real(1);
  for (int k = 0; k < 2000; ++k) {
    pid.step(constant_error(k % 2 == 0 ? kModerateError_mpa : -kModerateError_mpa), kPeriod_s,
             false);
    g_peak = std::max(g_peak, pid.loop_gain());
  }
  CHECK(g_peak > Real(1.2));  // it rose before the energies had filled (4 filter constants)
  const Real g_rung = pid.loop_gain();
  CHECK(g_rung < Real(1));
  CHECK(g_rung == Real(0.5));  // 2 s of ringing: 1.12·0.8^8 would be 0.19 without the floor
  for (int k = 0; k < 3000; ++k) pid.step(constant_error(Real(0.1)), kPeriod_s, false);
  CHECK(pid.loop_gain() <= g_rung);
  pid.reset();
  CHECK(pid.loop_gain() == Real(1));
}

// Property: with the fault blend at 1 (a corner declared dead) the loop gain does not act: the
// commands are the plain loop's, bit for bit.
TEST_CASE("Adaptive PID loop gain is inert at full fault blend", "[apid][loop-gain]") {
  AdaptivePid plain(b2_gains(), Guards{}, nominal_valve(0));
  AdaptivePid seeking(loop_gain_gains(), Guards{}, nominal_valve(0));
  for (int k = 0; k < 2000; ++k) {
    const CornerSignals s = constant_error(Real(0.1) * static_cast<Real>(k % 7));
    REQUIRE(seeking.step(s, kPeriod_s, true, Real(1)).spool_m ==
            plain.step(s, kPeriod_s, true, Real(1)).spool_m);
  }
  CHECK(seeking.loop_gain() > Real(1));  // it did rise; the blend kept it out of ū
}
