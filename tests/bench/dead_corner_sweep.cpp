// The dead-corner goals on many uncertain vehicles, with and without the bypass valves (issue 11),
// reported not asserted. For each seed in [FIRST, LAST] and each of fault-fr, fault-fl, fault-rr,
// fault-rl: the locked passive car (u ≡ 0, closed spools), the controller on the paper's hardware
// (no bypass) and the controller with plant.bypass on (the ECU opens a dead corner's bypass); a run
// passes when heave ≤ 0.5 and pitch, roll and the three accelerations ≤ 1 (RMS over passive), as
// tests/closed_loop/test_fault_goals.cpp. Prints the pass counts, the worst ratios and the
// failing runs.
// KEY=VALUE arguments after JOBS override controller parameters of the bypass runs only.
//   sftc_dead_corner_sweep FIRST LAST [CONTROLLER] [JOBS] [KEY=VALUE...]
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/metrics.hpp"
#include "experiment/scenario.hpp"
#include "experiment/simulation.hpp"

namespace {

using namespace sftc;

constexpr std::array<const char*, 4> kScenarios{"fault-fr", "fault-fl", "fault-rr", "fault-rl"};
constexpr double kHeaveMax = 0.5;

struct Ratios {
  std::array<double, 6> r{};  // heave, pitch, roll, acc z, acc θ, acc φ
  bool pass() const {
    return r[0] <= kHeaveMax &&
           std::all_of(r.begin() + 1, r.end(), [](double v) { return v <= 1.0; });
  }
};

Ratios ratios(const sil::Metrics& m, const sil::Metrics& p) {
  return {{m.heave.rms / p.heave.rms, m.pitch.rms / p.pitch.rms, m.roll.rms / p.roll.rms,
           m.acc_heave.rms / p.acc_heave.rms, m.acc_pitch.rms / p.acc_pitch.rms,
           m.acc_roll.rms / p.acc_roll.rms}};
}

sil::Metrics metrics_of(const sil::Scenario& sc, const fw::ControllerParams& params,
                        std::uint64_t seed) {
  sil::RunConfig cfg;
  cfg.scenario = sc;
  cfg.controller = params;
  cfg.seed = seed;
  return sil::compute_metrics(sil::run_in_process(cfg).trace);
}

struct Tally {
  int runs = 0, pass = 0;
  std::array<double, 6> worst{};
  int pitch_roll_06 = 0;  // pitch and roll both ≤ 0.6 (the moonshot)
  std::vector<std::string> failures;
  void add(const Ratios& x, const std::string& what) {
    ++runs;
    if (x.pass()) {
      ++pass;
    } else {
      failures.push_back(what);
    }
    if (x.r[1] <= 0.6 && x.r[2] <= 0.6) ++pitch_roll_06;
    for (std::size_t i = 0; i < 6; ++i) worst[i] = std::max(worst[i], x.r[i]);
  }
  void print(const char* name) const {
    std::printf(
        "%-10s pass %d / %d (%.2f %%); pitch and roll <= 0.6 on %d; worst heave %.3f pitch "
        "%.3f roll %.3f acc z %.3f acc pitch %.3f acc roll %.3f\n",
        name, pass, runs, runs ? 100.0 * pass / runs : 0.0, pitch_roll_06, worst[0], worst[1],
        worst[2], worst[3], worst[4], worst[5]);
    for (const auto& f : failures) std::printf("  fail %s\n", f.c_str());
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s FIRST LAST [CONTROLLER] [JOBS]\n", argv[0]);
    return 2;
  }
  const std::uint64_t first = std::strtoull(argv[1], nullptr, 10);
  const std::uint64_t last = std::strtoull(argv[2], nullptr, 10);
  const std::string controller = argc > 3 ? argv[3] : "apid-smc";
  const int jobs = argc > 4 ? std::atoi(argv[4]) : 2;
  const double tau = 1.0 / 30.0;
  const fw::ControllerParams passive = *sil::controller_variant("passive", tau);
  const fw::ControllerParams locked_hw = *sil::controller_variant(controller, tau);
  fw::ControllerParams bypass_hw = locked_hw;
  bypass_hw.faults.bypass_dead_corner = true;
  for (int a = 5; a < argc; ++a) {
    const std::string kv = argv[a];
    const auto eq = kv.find('=');
    const std::string err =
        eq == std::string::npos
            ? "expected KEY=VALUE"
            : sil::set_controller_param(bypass_hw, kv.substr(0, eq), kv.substr(eq + 1));
    if (!err.empty()) {
      std::fprintf(stderr, "%s: %s\n", kv.c_str(), err.c_str());
      return 2;
    }
  }

  std::vector<std::pair<std::size_t, std::uint64_t>> work;
  for (std::uint64_t s = first; s <= last; ++s)
    for (std::size_t c = 0; c < kScenarios.size(); ++c) work.emplace_back(c, s);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  Tally without, with;
  const auto worker = [&] {
    for (std::size_t k = next++; k < work.size(); k = next++) {
      const std::size_t c = work[k].first;  // not a structured binding: the lambda below uses it
      const std::uint64_t seed = work[k].second;
      sil::Scenario sc = *sil::builtin_scenario(kScenarios[c]);
      const sil::Metrics p = metrics_of(sc, passive, seed);
      const Ratios a = ratios(metrics_of(sc, locked_hw, seed), p);
      sc.plant.bypass.enabled = true;
      const Ratios b = ratios(metrics_of(sc, bypass_hw, seed), p);
      const auto what = [&](const Ratios& x) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s seed %llu: %.3f %.3f %.3f %.3f %.3f %.3f", kScenarios[c],
                      static_cast<unsigned long long>(seed), x.r[0], x.r[1], x.r[2], x.r[3], x.r[4],
                      x.r[5]);
        return std::string(buf);
      };
      const std::lock_guard<std::mutex> lock(mutex);
      without.add(a, what(a));
      with.add(b, what(b));
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::printf(
      "dead corner, %s, seeds %llu-%llu, 4 corners (ratios: heave pitch roll acc z acc "
      "pitch acc roll, RMS over the locked passive car)\n",
      controller.c_str(), static_cast<unsigned long long>(first),
      static_cast<unsigned long long>(last));
  without.print("no bypass");
  with.print("bypass");
  return 0;
}
