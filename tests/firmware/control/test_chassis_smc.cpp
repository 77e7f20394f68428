// Chassis sliding-mode controller with boundary layer (paper eq. (21)) and the time-delay estimate
// of the passive body terms (control/chassis_smc.hpp).
#include <catch2/catch.hpp>

#include "control/chassis_smc.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::fw::BodyMeasurement;
using sftc::fw::BodyReference;
using sftc::fw::ChassisSmc;
using sftc::fw::ChassisSmcGains;
using sftc::fw::Real;
using sftc::fw::Vec3;
using sftc::fw::Vec4;

constexpr Real kPeriod_s = Real(1e-3);
constexpr Real kMass_kg = Real(kNominalVehicle.body_mass_kg);
constexpr Real kArea_m2 = Real(kNominalVehicle.piston_area_m2);
// Float relative accuracy of a difference quotient and a four-term sum: ≈ 1e-6; margin 10×.
constexpr double kRelTolerance = 1e-5;

BodyMeasurement at_rest() {
  return BodyMeasurement{};
}

BodyMeasurement with_pose(const Vec3& pose) {
  BodyMeasurement b;
  b.pose = pose;
  return b;
}

BodyMeasurement with_rate(const Vec3& rate) {
  BodyMeasurement b;
  b.rate = rate;
  return b;
}

}  // namespace

// Property: a level body at rest on its (level) reference with no pressure asks for no force.
TEST_CASE("Chassis SMC asks for no force on a level body at rest", "[chassis_smc]") {
  ChassisSmc smc(ChassisSmcGains{}, kNominalVehicle);
  CHECK(smc.step(at_rest(), Vec4::Zero(), BodyReference{}, kPeriod_s) == Vec3::Zero());
}

// Property: a body below, nose-down and left-down w.r.t. a level reference gets a positive heave
// force, pitch moment and roll moment (all restoring, model.md sign conventions).
TEST_CASE("Chassis SMC pushes a displaced body back towards its reference", "[chassis_smc]") {
  ChassisSmc smc(ChassisSmcGains{}, kNominalVehicle);
  const Vec3 u = smc.step(with_pose(Vec3(Real(-0.01), Real(-0.005), Real(-0.005))), Vec4::Zero(),
                          BodyReference{}, kPeriod_s);
  CHECK(u[0] > 0);
  CHECK(u[1] > 0);
  CHECK(u[2] > 0);
}

// Property: the boundary-layer switching term is bounded by η, so for any pose error (at zero
// rate, zero passive estimate) |u_z| < η·M, and it approaches η·M for a large error.
TEST_CASE("Chassis SMC switching force is bounded by eta times the mass", "[chassis_smc]") {
  constexpr Real kHugeHeaveError_m = Real(-100);
  constexpr Real kNearBound = Real(0.999);  // s/(|s|+ε) with |s| = λ·100 ≫ ε = 0.237
  const ChassisSmcGains g;
  ChassisSmc smc(g, kNominalVehicle);
  const Vec3 u =
      smc.step(with_pose(Vec3(kHugeHeaveError_m, 0, 0)), Vec4::Zero(), BodyReference{}, kPeriod_s);
  CHECK(u[0] <= g.eta[0] * kMass_kg);
  CHECK(u[0] >= kNearBound * g.eta[0] * kMass_kg);
}

// Property: with no actuator pressure, the passive estimate is the body acceleration seen over
// the last period, (rate_k − rate_{k−1})/T.
TEST_CASE("Chassis SMC passive estimate is the seen acceleration without pressure",
          "[chassis_smc]") {
  const Vec3 rate1(Real(0.02), Real(-0.01), Real(0.03));
  ChassisSmc smc(ChassisSmcGains{}, kNominalVehicle);
  smc.step(at_rest(), Vec4::Zero(), BodyReference{}, kPeriod_s);
  CHECK(smc.passive_estimate() == Vec3::Zero());  // nothing seen yet after one sample
  smc.step(with_rate(rate1), Vec4::Zero(), BodyReference{}, kPeriod_s);
  const Vec3 expected = rate1 / kPeriod_s;
  for (Eigen::Index j = 0; j < 3; ++j) {
    CHECK(static_cast<double>(smc.passive_estimate()[j]) ==
          Approx(static_cast<double>(expected[j])).epsilon(kRelTolerance));
  }
}

// Property: with the body not accelerating, the passive heave estimate cancels what the measured
// pressures explain: f̂18 = −A_p·ΣP/M (mean of the two samples).
TEST_CASE("Chassis SMC passive estimate removes the actuator force the pressures explain",
          "[chassis_smc]") {
  const Vec4 pressure_pa(Real(1e6), Real(2e6), Real(-5e5), Real(3e5));
  ChassisSmc smc(ChassisSmcGains{}, kNominalVehicle);
  smc.step(at_rest(), pressure_pa, BodyReference{}, kPeriod_s);
  smc.step(at_rest(), pressure_pa, BodyReference{}, kPeriod_s);
  const double expected = -static_cast<double>(kArea_m2 * pressure_pa.sum() / kMass_kg);
  CHECK(static_cast<double>(smc.passive_estimate()[0]) == Approx(expected).epsilon(kRelTolerance));
}

// Property: reset() forgets the previous sample (the next passive estimate is zero again).
TEST_CASE("Chassis SMC reset forgets the previous sample", "[chassis_smc]") {
  ChassisSmc smc(ChassisSmcGains{}, kNominalVehicle);
  smc.step(at_rest(), Vec4::Zero(), BodyReference{}, kPeriod_s);
  smc.step(with_rate(Vec3(Real(0.1), 0, 0)), Vec4::Zero(), BodyReference{}, kPeriod_s);
  smc.reset();
  smc.step(with_rate(Vec3(Real(0.5), 0, 0)), Vec4::Zero(), BodyReference{}, kPeriod_s);
  CHECK(smc.passive_estimate() == Vec3::Zero());
}
