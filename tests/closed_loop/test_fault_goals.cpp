// Closed-loop goals of the core issue under actuator faults, on seeded uncertain vehicles.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "experiment/sensor_link.hpp"
#include "goal_runs.hpp"

using namespace sftc;

namespace {
constexpr int kSynchronousSeeds = 50;  // the count
constexpr int kDeadCornerSeeds = 10;   // per corner
constexpr double kMedianHeaveRecoveryMax_s = 4.5;
constexpr double kMedianPitchRecoveryMax_s = 5.0;
constexpr double kMedianRollRecoveryMax_s = 5.0;
constexpr double kDeadCornerHeaveRatioMax = 0.5;
constexpr double kNever = 1e9;  // a run that never recovers counts as later than any bound

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

TEST_CASE(
    "synchronous faults: every seed finite, heave peak within passive, median recovery in time",
    "[closed-loop]") {
  // Property: over 50 uncertain draws of the §8.4 schedule the runs stay finite, never heave more
  // than passive, and recover (heave ≤ 4.5 s, pitch ≤ 5 s, roll ≤ 5 s median, counted from t = 0).
  const auto nominal = test::run("nominal", "apid-smc", 1);
  std::vector<double> heave, pitch, roll;
  for (int seed = 1; seed <= kSynchronousSeeds; ++seed) {
    const auto s = static_cast<std::uint64_t>(seed);
    const auto controlled = test::run("synchronous-faults", "apid-smc", s);
    const auto passive = test::run("synchronous-faults", "passive", s);
    INFO("seed " << seed);
    REQUIRE(controlled.finite);
    const auto pm = sil::compute_metrics(passive.trace);
    CHECK(sil::compute_metrics(controlled.trace).heave.peak <= pm.heave.peak);
    const auto rec = sil::recovery_times(controlled.trace, nominal.trace, pm);
    heave.push_back(rec.heave.value_or(kNever));
    pitch.push_back(rec.pitch.value_or(kNever));
    roll.push_back(rec.roll.value_or(kNever));
  }
  CHECK(median(heave) <= kMedianHeaveRecoveryMax_s);
  CHECK(median(pitch) <= kMedianPitchRecoveryMax_s);
  CHECK(median(roll) <= kMedianRollRecoveryMax_s);
}

TEST_CASE("one dead actuator: heave halved, pitch, roll and accelerations within passive",
          "[closed-loop]") {
  // Property: with one actuator at zero input for the whole run, on every corner and seed, RMS
  // heave ≤ 50 % of passive and every other RMS metric ≤ passive.
  for (const std::string scenario : {"fault-fr", "fault-fl", "fault-rr", "fault-rl"}) {
    for (int seed = 1; seed <= kDeadCornerSeeds; ++seed) {
      const auto s = static_cast<std::uint64_t>(seed);
      const auto controlled = test::run(scenario, "apid-smc", s);
      const auto passive = test::run(scenario, "passive", s);
      INFO(scenario << " seed " << seed);
      REQUIRE(controlled.finite);
      const auto r =
          test::ratios(sil::compute_metrics(controlled.trace), sil::compute_metrics(passive.trace));
      CHECK(r.heave <= kDeadCornerHeaveRatioMax);
      CHECK(r.pitch <= 1.0);
      CHECK(r.roll <= 1.0);
      CHECK(r.acc_heave <= 1.0);
      CHECK(r.acc_pitch <= 1.0);
      CHECK(r.acc_roll <= 1.0);
    }
  }
}

TEST_CASE("one dead actuator with a bypass valve: the ECU opens it and meets the dead-corner goals",
          "[closed-loop][bypass]") {
  // Property: with plant.bypass on (the ECU configured for it, faults.bypass_dead_corner), on every
  // corner and seed the dead corner's bypass is open at the end (ρ̂ also flags a healthy corner on
  // some seeds, an isolation error of ρ̂, not asserted here), and RMS heave ≤ 50 % of the locked
  // passive car's and every other RMS metric ≤ passive.
  for (const std::string scenario : {"fault-fr", "fault-fl", "fault-rr", "fault-rl"}) {
    for (int seed = 1; seed <= kDeadCornerSeeds; ++seed) {
      const auto s = static_cast<std::uint64_t>(seed);
      sil::RunConfig cfg;
      cfg.scenario = *sil::builtin_scenario(scenario);
      cfg.scenario.plant.bypass.enabled = true;
      cfg.controller = *sil::controller_variant("apid-smc", test::kDefaultTau);
      cfg.controller.faults.bypass_dead_corner = true;
      cfg.seed = s;
      fw::Controller controller(cfg.controller);
      const auto controlled = sil::run_loop(
          cfg, [&controller](const plant::Outputs& y, std::uint64_t t_us, sil::ControlSample& out) {
            const fw::ControlOutput& o = controller.step(sil::to_sensor_sample(y), t_us);
            out.spool_cmd_m = o.spool_cmd_m.cast<double>();
            out.bypass_open = o.bypass_open;
          });
      const auto passive = test::run(scenario, "passive", s);
      INFO(scenario << " seed " << seed);
      REQUIRE(controlled.finite);
      const std::size_t dead = static_cast<std::size_t>(scenario == "fault-fr"   ? 0
                                                        : scenario == "fault-fl" ? 1
                                                        : scenario == "fault-rr" ? 2
                                                                                 : 3);
      CHECK(controller.output().bypass_open[dead]);
      const auto r =
          test::ratios(sil::compute_metrics(controlled.trace), sil::compute_metrics(passive.trace));
      CHECK(r.heave <= kDeadCornerHeaveRatioMax);
      CHECK(r.pitch <= 1.0);
      CHECK(r.roll <= 1.0);
      CHECK(r.acc_heave <= 1.0);
      CHECK(r.acc_pitch <= 1.0);
      CHECK(r.acc_roll <= 1.0);
    }
  }
}
