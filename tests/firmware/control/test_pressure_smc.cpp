// Baseline pressure loop of the "SMC of [18]": ū = Ṗ_d + K·sat(e/Φ), inverted through the valve
// (control/pressure_smc.hpp).
#include <catch2/catch.hpp>

#include "control/pressure_smc.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::fw::CornerSignals;
using sftc::fw::PressureSmc;
using sftc::fw::PressureSmcGains;
using sftc::fw::Real;
using sftc::fw::SpoolCommand;
using sftc::fw::ValveModel;

constexpr Real kSpoolLimit_m = Real(0.010);

ValveModel nominal_valve() {
  return ValveModel{Real(kNominalVehicle.supply_pressure_pa) / sftc::fw::kPaPerMPa,
                    Real(kNominalVehicle.gamma_flow), kSpoolLimit_m};
}

CornerSignals signals(Real ref_mpa, Real meas_mpa, Real ref_rate_mpa_per_s) {
  CornerSignals s;
  s.ref_mpa = ref_mpa;
  s.meas_mpa = meas_mpa;
  s.ref_rate_mpa_per_s = ref_rate_mpa_per_s;
  return s;
}

}  // namespace

// Property: on the reference with a still reference the spool stays closed.
TEST_CASE("Pressure SMC keeps the spool closed on a still reference with zero error",
          "[pressure_smc]") {
  const PressureSmc smc(PressureSmcGains{}, nominal_valve());
  CHECK(smc.step(signals(Real(2), Real(2), 0)).spool_m == Real(0));
}

// Property: outside the boundary layer the switching part is exactly ±K (sat = ±1), so the
// command equals the valve inversion of Ṗ_d ± K.
TEST_CASE("Pressure SMC applies the full switching gain outside the boundary layer",
          "[pressure_smc]") {
  const PressureSmcGains g;
  const PressureSmc smc(g, nominal_valve());
  const Real p = Real(1);
  const Real far = Real(10) * g.boundary_mpa;
  const SpoolCommand above = smc.step(signals(p + far, p, 0));
  const SpoolCommand below = smc.step(signals(p - far, p, 0));
  CHECK(above.spool_m ==
        sftc::fw::invert_valve(g.switching_mpa_per_s, p, g.flow_floor, nominal_valve()).spool_m);
  CHECK(below.spool_m ==
        sftc::fw::invert_valve(-g.switching_mpa_per_s, p, g.flow_floor, nominal_valve()).spool_m);
}

// Property: the reference rate is fed forward: with zero error the command realises ū = Ṗ_d.
TEST_CASE("Pressure SMC feeds the reference rate forward", "[pressure_smc]") {
  constexpr Real kRefRate_mpa_per_s = Real(50);
  const PressureSmcGains g;
  const PressureSmc smc(g, nominal_valve());
  const Real p = Real(1);
  CHECK(smc.step(signals(p, p, kRefRate_mpa_per_s)).spool_m ==
        sftc::fw::invert_valve(kRefRate_mpa_per_s, p, g.flow_floor, nominal_valve()).spool_m);
}
