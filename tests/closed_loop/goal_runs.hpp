#pragma once
// Shared set-up of the closed-loop goal tests: one in-process run of a built-in scenario, its
// passive twin (same scenario and seed) and the metric ratios between them.
#include <string>

#include "experiment/controller_variant.hpp"
#include "experiment/metrics.hpp"
#include "experiment/simulation.hpp"

namespace sftc::test {

inline constexpr double kDefaultTau = 1.0 / 30.0;

inline sil::RunResult run(const std::string& scenario, const std::string& controller,
                          std::uint64_t seed, double tau_s = kDefaultTau) {
  sil::RunConfig cfg;
  cfg.scenario = *sil::builtin_scenario(scenario);
  cfg.controller = *sil::controller_variant(controller, tau_s);
  cfg.seed = seed;
  return sil::run_in_process(cfg);
}

/// Controlled metric over passive metric, per axis: RMS and peak.
struct Ratios {
  double heave, pitch, roll, acc_heave, acc_pitch, acc_roll;
  double peak_heave, peak_pitch, peak_roll;
};

inline Ratios ratios(const sil::Metrics& m, const sil::Metrics& p) {
  return {m.heave.rms / p.heave.rms,         m.pitch.rms / p.pitch.rms,
          m.roll.rms / p.roll.rms,           m.acc_heave.rms / p.acc_heave.rms,
          m.acc_pitch.rms / p.acc_pitch.rms, m.acc_roll.rms / p.acc_roll.rms,
          m.heave.peak / p.heave.peak,       m.pitch.peak / p.pitch.peak,
          m.roll.peak / p.roll.peak};
}

}  // namespace sftc::test
