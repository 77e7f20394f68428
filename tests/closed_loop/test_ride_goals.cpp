// Ride control on real roads (issue 11, README "Ride control"): APID-SMC with the ride law against
// the conventional car (same car, actuators removed) on the built-in road scenarios.
#include <catch2/catch.hpp>

#include "experiment/experiment.hpp"
#include "experiment/simulation.hpp"

using namespace sftc;

namespace {
constexpr double kSlowTau_s = 1.0 / 30.0;
constexpr double kFastTau_s = 0.003;
constexpr double kFastPeriod_s = 0.0005;  // τ = 3 ms runs at 2 kHz (issue 11's setting)
constexpr std::uint64_t kRoadSeed = 1;    // a tuning seed: these tests prove properties, the
                                          // reported figures come from seeds 101-110

struct RidePair {
  sil::RideResults product, conventional;
};

RidePair ride_pair(const std::string& scenario, double tau_s, double period_s,
                   std::uint64_t seed = kRoadSeed, const sil::ParamOverrides& overrides = {}) {
  const sil::Experiment e = sil::make_experiment(*sil::builtin_scenario(scenario), "apid-smc", seed,
                                                 tau_s, period_s, overrides);
  const sil::RunResult product = sil::run_in_process(sil::run_config(e));
  const sil::RunResult conventional = sil::run_in_process(sil::conventional_config(e));
  REQUIRE(product.finite);
  REQUIRE(product.ride);
  REQUIRE(conventional.ride);
  return {*product.ride, *conventional.ride};
}

double worst(const sil::PerCornerD& v) {
  double m = v[0];
  for (const double x : v) m = std::max(m, x);
  return m;
}

std::int64_t total(const std::array<std::int64_t, 4>& v) {
  return v[0] + v[1] + v[2] + v[3];
}
}  // namespace

TEST_CASE("APID-SMC runs the ride law on road scenarios and the paper's law on the paper's",
          "[closed-loop]") {
  // Property: the law is chosen by one explicit parameter, ride.enabled, set for road scenarios
  // (and only for APID-SMC); an override has the last word.
  const auto road =
      sil::make_experiment(*sil::builtin_scenario("iso-b-20"), "apid-smc", 1, kSlowTau_s, 1e-3, {});
  const auto paper =
      sil::make_experiment(*sil::builtin_scenario("nominal"), "apid-smc", 1, kSlowTau_s, 1e-3, {});
  const auto smc =
      sil::make_experiment(*sil::builtin_scenario("iso-b-20"), "smc", 1, kSlowTau_s, 1e-3, {});
  const auto forced_off = sil::make_experiment(*sil::builtin_scenario("iso-b-20"), "apid-smc", 1,
                                               kSlowTau_s, 1e-3, {{"ride.enabled", "false"}});
  CHECK(road.params.ride.enabled);
  CHECK_FALSE(paper.params.ride.enabled);
  CHECK_FALSE(smc.params.ride.enabled);
  CHECK_FALSE(forced_off.params.ride.enabled);
}

TEST_CASE("With the fast spool the ride law rides softer than the conventional car on ISO B",
          "[closed-loop]") {
  // Property: on iso-b-20 at τ = 3 ms, 2 kHz, Wk at the CG is at most 0.9× the conventional car's
  // and the worst corner's dynamic tyre load at most 1.05× (issue 11 asks 0.8× and 1.0×; README
  // "Ride control" has the measured frontier), with no tyre lift-off.
  const RidePair r = ride_pair("iso-b-20", kFastTau_s, kFastPeriod_s);
  CHECK(r.product.wk_rms_cg_mps2 <= 0.9 * r.conventional.wk_rms_cg_mps2);
  CHECK(worst(r.product.dtl_rms) <= 1.05 * worst(r.conventional.dtl_rms));
  CHECK(worst(r.product.lift_off_fraction) == 0.0);
}

TEST_CASE("With the paper's spool the ride law rides softer than the conventional car on ISO B",
          "[closed-loop]") {
  // Property: on iso-b-20 at τ = 1/30 s, 1 kHz, Wk at the CG ≤ 0.9× and DTL ≤ 1.1× the
  // conventional car's (issue 11's goal at the paper's τ), with no tyre lift-off.
  const RidePair r = ride_pair("iso-b-20", kSlowTau_s, 1e-3);
  CHECK(r.product.wk_rms_cg_mps2 <= 0.9 * r.conventional.wk_rms_cg_mps2);
  CHECK(worst(r.product.dtl_rms) <= 1.1 * worst(r.conventional.dtl_rms));
  CHECK(worst(r.product.lift_off_fraction) == 0.0);
}

TEST_CASE("On the road events the ride law neither hits a bump stop nor lifts a tyre",
          "[closed-loop]") {
  // Property: on bump-10, pothole-10 and bump-left-10, at both spool time constants, no bump-stop
  // contact and no lift-off where the conventional car has none.
  for (const char* scenario : {"bump-10", "pothole-10", "bump-left-10"}) {
    for (const auto& [tau_s, period_s] :
         {std::pair{kSlowTau_s, 1e-3}, {kFastTau_s, kFastPeriod_s}}) {
      INFO(scenario << " tau " << tau_s << " s");
      const RidePair r = ride_pair(scenario, tau_s, period_s);
      if (total(r.conventional.bump_stop_contacts) == 0) {
        CHECK(total(r.product.bump_stop_contacts) == 0);
      }
      if (worst(r.conventional.lift_off_fraction) == 0.0) {
        CHECK(worst(r.product.lift_off_fraction) == 0.0);
      }
    }
  }
}

TEST_CASE("The lift-off guard keeps a tyre on the road that the ride law alone lifts",
          "[closed-loop]") {
  // Property: on iso-c-20, at τ = 1/30 s road seed 9 and at τ = 3 ms road seed 5 (tuning seeds on
  // which the ride law without the guard lifts a tyre and the conventional car does not), the
  // guard (off by default, on here at 0.5 N/N) keeps every tyre on the road.
  struct Case {
    double tau_s, period_s;
    std::uint64_t seed;
  };
  for (const Case c : {Case{kSlowTau_s, 1e-3, 9}, Case{kFastTau_s, kFastPeriod_s, 5}}) {
    INFO("tau " << c.tau_s << " s, road seed " << c.seed);
    const RidePair guarded =
        ride_pair("iso-c-20", c.tau_s, c.period_s, c.seed, {{"ride.lift_guard_gain", "0.5"}});
    const RidePair unguarded =
        ride_pair("iso-c-20", c.tau_s, c.period_s, c.seed, {{"ride.lift_guard_gain", "0"}});
    REQUIRE(worst(guarded.conventional.lift_off_fraction) == 0.0);
    CHECK(worst(unguarded.product.lift_off_fraction) > 0.0);
    CHECK(worst(guarded.product.lift_off_fraction) == 0.0);
  }
}
