// Valve inversion u = ū/(γ·f_f), f_f = √max(P_s − sgn(ū)P, floor·P_s) (paper eq. (42) with a
// floor; control/corner_loop.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "control/corner_loop.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::fw::Real;
using sftc::fw::SpoolCommand;
using sftc::fw::ValveModel;

constexpr double kPaPerMPa = 1e6;
constexpr double kSupply_mpa = kNominalVehicle.supply_pressure_pa / kPaPerMPa;
constexpr double kGamma = kNominalVehicle.gamma_flow;
constexpr Real kFlowFloor = Real(0.04);
constexpr Real kSpoolLimit_m = Real(0.010);
// Float evaluation of a sqrt and two divisions: a few ulp; 1e-6 relative leaves margin.
constexpr double kRelTolerance = 1e-6;

ValveModel valve(Real spool_limit_m) {
  return ValveModel{Real(kSupply_mpa), Real(kGamma), spool_limit_m};
}

/// u = ū/(γ·√(drop)) with ū in MPa/s and the pressure drop in MPa (double reference).
double expected_spool(double rate_mpa_per_s, double drop_mpa) {
  return rate_mpa_per_s * kPaPerMPa / (kGamma * std::sqrt(drop_mpa * kPaPerMPa));
}

}  // namespace

// Property: filling (ū > 0) uses the supply-side drop P_s − P.
TEST_CASE("Valve inversion for a rising pressure divides by gamma*sqrt(Ps - P)", "[valve]") {
  constexpr double kRate_mpa_per_s = 1000.0, kPressure_mpa = 2.0;
  const SpoolCommand cmd =
      sftc::fw::invert_valve(Real(kRate_mpa_per_s), Real(kPressure_mpa), kFlowFloor, valve(0));
  CHECK(
      static_cast<double>(cmd.spool_m) ==
      Approx(expected_spool(kRate_mpa_per_s, kSupply_mpa - kPressure_mpa)).epsilon(kRelTolerance));
  CHECK_FALSE(cmd.saturated);
}

// Property: venting (ū < 0) uses the return-side drop P_s + P and gives a negative spool.
TEST_CASE("Valve inversion for a falling pressure divides by gamma*sqrt(Ps + P)", "[valve]") {
  constexpr double kRate_mpa_per_s = -1000.0, kPressure_mpa = 2.0;
  const SpoolCommand cmd =
      sftc::fw::invert_valve(Real(kRate_mpa_per_s), Real(kPressure_mpa), kFlowFloor, valve(0));
  CHECK(
      static_cast<double>(cmd.spool_m) ==
      Approx(expected_spool(kRate_mpa_per_s, kSupply_mpa + kPressure_mpa)).epsilon(kRelTolerance));
}

// Property: when the drop falls below floor·P_s (here P = P_s, drop 0) the floor keeps the
// inverse finite: f_f = √(floor·P_s).
TEST_CASE("Valve inversion floors the pressure drop at floor*Ps", "[valve]") {
  constexpr double kRate_mpa_per_s = 100.0;
  const SpoolCommand cmd =
      sftc::fw::invert_valve(Real(kRate_mpa_per_s), Real(kSupply_mpa), kFlowFloor, valve(0));
  CHECK(std::isfinite(cmd.spool_m));
  CHECK(static_cast<double>(cmd.spool_m) ==
        Approx(expected_spool(kRate_mpa_per_s, static_cast<double>(kFlowFloor) * kSupply_mpa))
            .epsilon(kRelTolerance));
}

// Property: a command beyond the spool limit is clipped to ±limit with its sign and flagged.
TEST_CASE("Valve inversion saturates at the spool limit and sets the flag", "[valve]") {
  constexpr Real kHugeRate_mpa_per_s = Real(1e7);
  const SpoolCommand up =
      sftc::fw::invert_valve(kHugeRate_mpa_per_s, 0, kFlowFloor, valve(kSpoolLimit_m));
  const SpoolCommand down =
      sftc::fw::invert_valve(-kHugeRate_mpa_per_s, 0, kFlowFloor, valve(kSpoolLimit_m));
  CHECK(up.saturated);
  CHECK(up.spool_m == kSpoolLimit_m);
  CHECK(down.saturated);
  CHECK(down.spool_m == -kSpoolLimit_m);
}

// Property: a spool limit ≤ 0 disables saturation.
TEST_CASE("Valve inversion does not saturate with the limit disabled", "[valve]") {
  constexpr Real kHugeRate_mpa_per_s = Real(1e7);
  const SpoolCommand cmd = sftc::fw::invert_valve(kHugeRate_mpa_per_s, 0, kFlowFloor, valve(0));
  CHECK_FALSE(cmd.saturated);
  CHECK(cmd.spool_m > kSpoolLimit_m);
}

// Property: zero requested rate gives a closed spool.
TEST_CASE("Valve inversion of a zero rate is a closed spool", "[valve]") {
  const SpoolCommand cmd = sftc::fw::invert_valve(0, Real(3.0), kFlowFloor, valve(kSpoolLimit_m));
  CHECK(cmd.spool_m == Real(0));
  CHECK_FALSE(cmd.saturated);
}
