// Fault detection and isolation by the actuator model (issue 11): a dead actuator is declared weak
// fast, and it is the first corner declared; a healthy one is not declared weak on rough roads.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "goal_runs.hpp"

using namespace sftc;

namespace {
constexpr int kSeeds = 10;               // tuning seeds (the report uses 1001 and up)
constexpr double kDetectionMax_s = 0.3;  // the worst-case latency
constexpr double kWeak = 0.5;            // kCornerWeak
}  // namespace

TEST_CASE("actuator-model FDI declares a dead actuator weak within 300 ms, that corner first",
          "[closed-loop]") {
  // Property: with ρ̂ from the actuator model, on every corner and seed, the dead corner's ρ̂ falls
  // below 0.5 within 0.3 s of the start, and no other corner's does before it.
  const char* scenarios[] = {"fault-fr", "fault-fl", "fault-rr", "fault-rl"};
  for (std::size_t dead = 0; dead < 4; ++dead) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      sil::RunConfig cfg;
      cfg.scenario = *sil::builtin_scenario(scenarios[dead]);
      cfg.controller = *sil::controller_variant("apid-smc", test::kDefaultTau);
      cfg.controller.faults.source = fw::EffectivenessSource::kActuatorModel;
      cfg.seed = static_cast<std::uint64_t>(seed);
      const auto run = sil::run_in_process(cfg);
      double detected_s = -1;
      bool other_first = false;
      for (const auto& r : run.trace) {
        for (std::size_t c = 0; c < 4; ++c) {
          if (c != dead && r.rho_hat[c] < kWeak && detected_s < 0) other_first = true;
        }
        if (r.rho_hat[dead] < kWeak) {
          detected_s = r.t_s;
          break;
        }
      }
      INFO(scenarios[dead] << " seed " << seed << " detected at " << detected_s << " s");
      CHECK(detected_s >= 0);
      CHECK(detected_s <= kDetectionMax_s);
      CHECK_FALSE(other_first);
    }
  }
}

TEST_CASE("actuator-model FDI declares no healthy actuator weak on the rough roads",
          "[closed-loop]") {
  // Property: with ρ̂ from the actuator model (feasibility-weighted), on fault-free uncertain
  // vehicles over the ISO C and D roads and the events, where a healthy actuator loses tracking,
  // no corner's ρ̂ falls below 0.5 (issue 11: no false alarms).
  const char* roads[] = {"iso-c-10", "iso-c-20", "iso-c-30",   "iso-d-10",    "iso-d-20",
                         "iso-d-30", "bump-10",  "pothole-10", "bump-left-10"};
  for (const char* road : roads) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      sil::RunConfig cfg;
      cfg.scenario = *sil::builtin_scenario(road);
      cfg.scenario.uncertain = true;
      cfg.controller = *sil::controller_variant("apid-smc", test::kDefaultTau);
      cfg.controller.faults.source = fw::EffectivenessSource::kActuatorModel;
      cfg.seed = static_cast<std::uint64_t>(seed);
      double lowest = 1;
      for (const auto& r : sil::run_in_process(cfg).trace)
        for (const double v : r.rho_hat) lowest = std::min(lowest, v);
      INFO(road << " seed " << seed << " lowest rho_hat " << lowest);
      CHECK(lowest >= kWeak);
    }
  }
}
