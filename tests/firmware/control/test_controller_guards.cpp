// The ECU guards of the firmware core (control/controller.hpp, controller_params.hpp "Guards"):
// non-finite input rejection, pressure-reference clamp, spool saturation, and the passive mode.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "control/controller.hpp"
#include "sensor_trajectory.hpp"

namespace {

using sftc::fw::Controller;
using sftc::fw::ControllerKind;
using sftc::fw::ControllerParams;
using sftc::fw::ControlOutput;
using sftc::fw::Real;
using sftc::fw::SensorSample;
using sftc::fw::Vec3;
using sftc::fw::Vec4;
using sftc::test::sample_time_us;
using sftc::test::sine_sensor_sample;

constexpr double kPeriod_s = 1e-3;
constexpr long kWarmUp = 200;       // periods of realistic input before the event under test
constexpr long kPassiveRun = 2000;  // periods the passive controller is watched for
constexpr int kSensorFields = 10;   // SensorSample: P×4, pose (z, θ, φ), rate (ż, θ̇, φ̇)
// "The clamp is reached": within float rounding (a few ulp) of the limit.
constexpr Real kReachedFraction = Real(1) - Real(1e-6);
// A body 1 m below its level reference and falling at 5 m/s: an error far beyond any road.
const Vec3 kHugePoseError(Real(-1.0), Real(0.2), Real(-0.2));
const Vec3 kHugeRateError(Real(-5.0), Real(1.0), Real(-1.0));

ControllerParams params_for(ControllerKind kind) {
  ControllerParams p;
  p.kind = kind;
  p.period_s = static_cast<Real>(kPeriod_s);
  return p;
}

/// Run the controller on the sine trajectory for `periods` periods starting at period 0.
void warm_up(Controller& controller, long periods) {
  for (long k = 0; k < periods; ++k) {
    controller.step(sine_sensor_sample(static_cast<double>(k) * kPeriod_s),
                    sample_time_us(k, kPeriod_s));
  }
}

/// The sample of period k with field `field` (0..9: P×4, pose×3, rate×3) replaced by `value`.
SensorSample poisoned_sample(long k, int field, Real value) {
  SensorSample y = sine_sensor_sample(static_cast<double>(k) * kPeriod_s);
  if (field < 4) {
    y.pressure_pa[field] = value;
  } else if (field < 7) {
    y.pose[field - 4] = value;
  } else {
    y.rate[field - 7] = value;
  }
  return y;
}

SensorSample displaced_body() {
  SensorSample y;
  y.pose = kHugePoseError;
  y.rate = kHugeRateError;
  return y;
}

Real pressure_ref_limit(const ControllerParams& p) {
  return p.guards.pressure_ref_fraction * sftc::fw::to_real(p.vehicle.supply_pressure_pa);
}

}  // namespace

// Property: a NaN in any of the ten sensor fields yields spool commands of exactly 0 and only
// the kInputRejected flag, for both active controllers.
TEST_CASE("Controller rejects a NaN in any sensor field with closed spools and the rejected flag",
          "[controller][guards]") {
  const ControllerKind kind = GENERATE(ControllerKind::kSmc, ControllerKind::kApidSmc);
  const int field = GENERATE(range(0, kSensorFields));
  Controller controller(params_for(kind));
  warm_up(controller, kWarmUp);
  const ControlOutput& out =
      controller.step(poisoned_sample(kWarmUp, field, std::numeric_limits<Real>::quiet_NaN()),
                      sample_time_us(kWarmUp, kPeriod_s));
  CHECK(out.spool_cmd_m == Vec4::Zero());
  CHECK(out.flags == sftc::fw::kInputRejected);
}

// Property: ±Inf is rejected the same way as NaN.
TEST_CASE("Controller rejects an infinite sensor value with closed spools and the rejected flag",
          "[controller][guards]") {
  const Real value =
      GENERATE(std::numeric_limits<Real>::infinity(), -std::numeric_limits<Real>::infinity());
  const int field = GENERATE(range(0, kSensorFields));
  Controller controller(params_for(ControllerKind::kApidSmc));
  warm_up(controller, kWarmUp);
  const ControlOutput& out =
      controller.step(poisoned_sample(kWarmUp, field, value), sample_time_us(kWarmUp, kPeriod_s));
  CHECK(out.spool_cmd_m == Vec4::Zero());
  CHECK(out.flags == sftc::fw::kInputRejected);
}

// Property: the finite sample after a rejected one is processed normally, from a clean start:
// its output equals that of a freshly constructed controller given the same sample.
TEST_CASE("Controller processes the next finite sample after a rejected one like a fresh start",
          "[controller][guards]") {
  const ControllerKind kind = GENERATE(ControllerKind::kSmc, ControllerKind::kApidSmc);
  Controller controller(params_for(kind));
  Controller fresh(params_for(kind));
  warm_up(controller, kWarmUp);
  controller.step(poisoned_sample(kWarmUp, 0, std::numeric_limits<Real>::quiet_NaN()),
                  sample_time_us(kWarmUp, kPeriod_s));
  const long next = kWarmUp + 1;
  const SensorSample y = sine_sensor_sample(static_cast<double>(next) * kPeriod_s);
  const ControlOutput after = controller.step(y, sample_time_us(next, kPeriod_s));
  const ControlOutput expected = fresh.step(y, sample_time_us(next, kPeriod_s));
  CHECK((after.flags & sftc::fw::kInputRejected) == 0);
  CHECK(after.spool_cmd_m == expected.spool_cmd_m);
  CHECK(after.pressure_ref_pa == expected.pressure_ref_pa);
  CHECK(after.flags == expected.flags);
  CHECK(after.spool_cmd_m.allFinite());
}

// Property: with the clamp on, |P_d| ≤ 0.8·P_s for any body error, and the clamp is reached.
// Holds both for per-corner clipping and for the tilt-first allocation within the clamp.
TEST_CASE("Controller clamps the pressure reference to 0.8 Ps for huge body errors",
          "[controller][guards]") {
  const ControllerKind kind = GENERATE(ControllerKind::kSmc, ControllerKind::kApidSmc);
  const bool tilt_first = GENERATE(false, true);
  ControllerParams p = params_for(kind);
  p.guards.prioritize_tilt = tilt_first;
  Controller controller(p);
  const ControlOutput& out = controller.step(displaced_body(), 0);
  CHECK(out.pressure_ref_pa.cwiseAbs().maxCoeff() <= pressure_ref_limit(p));
  CHECK(out.pressure_ref_pa.cwiseAbs().maxCoeff() >= kReachedFraction * pressure_ref_limit(p));
}

// Property: with the clamp switched off the same body error asks for more than 0.8·P_s (the
// switch is effective, and the clamp test above is not vacuous).
TEST_CASE("Controller pressure reference exceeds 0.8 Ps for huge body errors with the clamp off",
          "[controller][guards]") {
  ControllerParams p = params_for(ControllerKind::kApidSmc);
  p.guards.clamp_pressure_ref = false;
  Controller controller(p);
  const ControlOutput& out = controller.step(displaced_body(), 0);
  CHECK(out.pressure_ref_pa.cwiseAbs().maxCoeff() > pressure_ref_limit(p));
}

// Property: with saturation on, |u| ≤ 10 mm however hard the loops push, the limit is reached and
// the kSpoolSaturated flag is raised. The pressure loops get gains far above any tuning
// (ū ≈ 1e7 MPa/s for the 8 MPa error of a huge body displacement, i.e. u of metres) so that the
// test exercises the guard whatever the current tuning is.
TEST_CASE("Controller saturates spool commands at 10 mm and flags it", "[controller][guards]") {
  constexpr Real kAggressiveGain_per_s = Real(1e6);  // APID k_p0 [1/s], SMC K [MPa/s]
  const ControllerKind kind = GENERATE(ControllerKind::kSmc, ControllerKind::kApidSmc);
  ControllerParams p = params_for(kind);
  p.apid.kp0_per_s = kAggressiveGain_per_s;
  p.pressure_smc.switching_mpa_per_s = kAggressiveGain_per_s;
  Controller controller(p);
  const ControlOutput& out = controller.step(displaced_body(), 0);
  CHECK(out.spool_cmd_m.cwiseAbs().maxCoeff() == p.guards.spool_limit_m);
  CHECK((out.flags & sftc::fw::kSpoolSaturated) != 0);
}

// Property: with saturation switched off the same drive commands more than 10 mm (the switch is
// effective, and the saturation test above is not vacuous).
TEST_CASE("Controller spool commands exceed 10 mm with saturation off", "[controller][guards]") {
  constexpr Real kAggressiveGain_per_s = Real(1e6);
  ControllerParams p = params_for(ControllerKind::kApidSmc);
  p.apid.kp0_per_s = kAggressiveGain_per_s;
  p.guards.saturate_spool = false;
  Controller controller(p);
  const ControlOutput& out = controller.step(displaced_body(), 0);
  CHECK(out.spool_cmd_m.cwiseAbs().maxCoeff() > p.guards.spool_limit_m);
  CHECK((out.flags & sftc::fw::kSpoolSaturated) == 0);
}

// Property: for any finite sensor sample — even an absurd one such as a corrupted frame that
// decodes to ±FLT_MAX — the spool commands are finite and within the limit, and the next
// ordinary sample gets a finite command again (no NaN latched in the loop memories).
TEST_CASE("Controller commands finite spools for an extreme but finite sensor value",
          "[controller][guards]") {
  const ControllerKind kind = GENERATE(ControllerKind::kSmc, ControllerKind::kApidSmc);
  const int field = GENERATE(range(0, kSensorFields));
  const Real value =
      GENERATE(std::numeric_limits<Real>::max(), std::numeric_limits<Real>::lowest());
  const ControllerParams p = params_for(kind);
  Controller controller(p);
  warm_up(controller, kWarmUp);
  const ControlOutput extreme =
      controller.step(poisoned_sample(kWarmUp, field, value), sample_time_us(kWarmUp, kPeriod_s));
  const long next = kWarmUp + 1;
  const ControlOutput after = controller.step(
      sine_sensor_sample(static_cast<double>(next) * kPeriod_s), sample_time_us(next, kPeriod_s));
  CHECK(extreme.spool_cmd_m.allFinite());
  CHECK(extreme.spool_cmd_m.cwiseAbs().maxCoeff() <= p.guards.spool_limit_m);
  CHECK(after.spool_cmd_m.allFinite());
}

// Property: the clamp |P_d| ≤ 0.8·P_s holds at every period of a hard-driven run (body motion
// 10× the realistic trajectory, so the clamp is active most of the time), both with per-corner
// clipping and with the tilt-first allocation, with and without fault-aware re-allocation.
TEST_CASE("Controller pressure reference never exceeds 0.8 Ps over a hard-driven run",
          "[controller][guards]") {
  constexpr Real kHardDrive = Real(10);  // × body pose and rate of the sine trajectory
  constexpr long kRun = 10000;           // 10 s at 1 kHz
  const bool tilt_first = GENERATE(false, true);
  const bool reallocate = GENERATE(false, true);
  ControllerParams p = params_for(ControllerKind::kApidSmc);
  p.guards.prioritize_tilt = tilt_first;
  p.faults.reallocate = reallocate;
  Controller controller(p);
  Real largest = 0;
  for (long k = 0; k < kRun; ++k) {
    SensorSample y = sine_sensor_sample(static_cast<double>(k) * kPeriod_s);
    y.pose *= kHardDrive;
    y.rate *= kHardDrive;
    largest = std::max(
        largest,
        controller.step(y, sample_time_us(k, kPeriod_s)).pressure_ref_pa.cwiseAbs().maxCoeff());
  }
  CHECK(largest <= pressure_ref_limit(p));
  CHECK(largest >= kReachedFraction * pressure_ref_limit(p));
}

// Property: the passive controller (u ≡ 0) outputs exactly zero spool commands on any input,
// including non-finite samples.
TEST_CASE("Passive controller outputs exactly zero spool commands", "[controller][guards]") {
  Controller controller(params_for(ControllerKind::kPassive));
  bool all_zero = true;
  for (long k = 0; k < kPassiveRun; ++k) {
    all_zero = all_zero && controller
                                   .step(sine_sensor_sample(static_cast<double>(k) * kPeriod_s),
                                         sample_time_us(k, kPeriod_s))
                                   .spool_cmd_m == Vec4::Zero();
  }
  const ControlOutput& poisoned =
      controller.step(poisoned_sample(kPassiveRun, 4, std::numeric_limits<Real>::quiet_NaN()),
                      sample_time_us(kPassiveRun, kPeriod_s));
  CHECK(all_zero);
  CHECK(poisoned.spool_cmd_m == Vec4::Zero());
  CHECK(controller.step(displaced_body(), 0).spool_cmd_m == Vec4::Zero());
}
