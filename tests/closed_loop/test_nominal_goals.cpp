// Closed-loop goals of the core issue on the fault-free nominal road (1 kHz, float firmware).
#include <catch2/catch.hpp>

#include "experiment/experiment.hpp"
#include "experiment/scenario_file.hpp"
#include "goal_runs.hpp"

using namespace sftc;

namespace {
constexpr double kDisplacementRatioMax = 0.20;  // ≥ 80 % lower RMS heave, pitch, roll
constexpr double kAccelerationRatioMax = 0.50;  // ≥ 50 % lower RMS accelerations
constexpr std::uint64_t kSeed = 1;              // nominal is deterministic; the seed is unused

void check_goals(const test::Ratios& r) {
  CHECK(r.heave <= kDisplacementRatioMax);
  CHECK(r.pitch <= kDisplacementRatioMax);
  CHECK(r.roll <= kDisplacementRatioMax);
  CHECK(r.acc_heave <= kAccelerationRatioMax);
  CHECK(r.acc_pitch <= kAccelerationRatioMax);
  CHECK(r.acc_roll <= kAccelerationRatioMax);
}

void require_nominal_goals(double tau_s) {
  const auto controlled = test::run("nominal", "apid-smc", kSeed, tau_s);
  const auto passive = test::run("nominal", "passive", kSeed, tau_s);
  REQUIRE(controlled.finite);
  check_goals(
      test::ratios(sil::compute_metrics(controlled.trace), sil::compute_metrics(passive.trace)));
}
}  // namespace

TEST_CASE("APID-SMC at tau = 1/30 s cuts nominal displacement by 80 % and acceleration by 50 %",
          "[closed-loop]") {
  // Property: against passive on the nominal road, RMS ratios ≤ 0.2 (z, θ, φ) and ≤ 0.5 (z̈, θ̈, φ̈).
  require_nominal_goals(test::kDefaultTau);
}

TEST_CASE("APID-SMC at tau = 3 ms cuts nominal displacement by 80 % and acceleration by 50 %",
          "[closed-loop]") {
  // Property: the same goal with the fast spool and its gain set (control/gain_sets.hpp).
  require_nominal_goals(0.003);
}

TEST_CASE("APID-SMC beats the SMC baseline on heave and pitch", "[closed-loop]") {
  // Property: on the nominal road, RMS heave and pitch of APID-SMC are below those of the baseline,
  // for the slow (1/30 s) and the fast (3 ms) spool, each with its gain set.
  for (const double tau_s : {test::kDefaultTau, 0.003}) {
    INFO("tau " << tau_s << " s");
    const auto apid = sil::compute_metrics(test::run("nominal", "apid-smc", kSeed, tau_s).trace);
    const auto smc = sil::compute_metrics(test::run("nominal", "smc", kSeed, tau_s).trace);
    CHECK(apid.heave.rms < smc.heave.rms);
    CHECK(apid.pitch.rms < smc.pitch.rms);
  }
}

TEST_CASE("With datasheet sensor noise the calibrated APID-SMC still meets the nominal goals",
          "[closed-loop]") {
  // Property: sil/scenarios/nominal-datasheet-sensors.toml (noisy sensors, passive-term observer)
  // keeps RMS ratios ≤ 0.2 / ≤ 0.5 against passive, while noise-free gains on the same noise do
  // not.
  const sil::ScenarioFile sf =
      sil::load_scenario_file(SFTC_SOURCE_DIR "/sil/scenarios/nominal-datasheet-sensors.toml");
  REQUIRE(sf.scenario.sensors.enabled());
  double period_s = 1e-3;
  sil::RunConfig cfg;
  cfg.scenario = sf.scenario;
  cfg.controller =
      sil::make_controller_params(*sf.controller, test::kDefaultTau, period_s, sf.gains);
  const auto controlled = sil::run_in_process(cfg);
  sil::RunConfig uncalibrated = cfg;
  uncalibrated.controller = *sil::controller_variant("apid-smc", test::kDefaultTau);
  const auto naive = sil::run_in_process(uncalibrated);
  const auto passive = test::run("nominal", "passive", kSeed);
  REQUIRE(controlled.finite);
  const auto p = sil::compute_metrics(passive.trace);
  check_goals(test::ratios(sil::compute_metrics(controlled.trace), p));
  // The noise is strong enough to matter: differentiating it breaks the goal.
  CHECK(test::ratios(sil::compute_metrics(naive.trace), p).roll > kDisplacementRatioMax);
}
