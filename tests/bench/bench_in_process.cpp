// Benchmark (reported, not asserted): wall time of a 10 s in-process run, plant + firmware core on
// one core, median of repeated runs, and the real-time factor. Usage: sftc_bench_in_process [REPS]
// [roads]; `roads` times the nominal scenario on the paper's road against an ISO 8608 class C road
// (same binary, 22 m/s) and prints the ratio (issue 10's goal: at most 1.2).
// `sftc_bench_in_process campaign SCENARIO SEED_FROM SEED_TO DURATION_S` runs, one after the other
// on this thread, exactly the simulations of a campaign of SCENARIO × {passive, apid-smc} over
// those seeds (each seed: the passive run, which is also the apid-smc run's reference, and the
// apid-smc run; resolved as sftc-sil campaign resolves them), for tools/bench-campaign.sh's
// overhead figure.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "experiment/run_options.hpp"
#include "experiment/simulation.hpp"

using namespace sftc;

namespace {

double median_wall_s(const sil::RunConfig& cfg, int reps) {
  std::vector<double> wall;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = sil::run_in_process(cfg);
    const auto t1 = std::chrono::steady_clock::now();
    if (!result.finite) std::printf("warning: run diverged\n");
    wall.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  return wall[wall.size() / 2];
}

int bench_roads(int reps) {
  // iso_c: nominal on an ISO class C road (ride criteria on, as on every road);
  // iso-c-20: the built-in road scenario (bump stops and tyre lift-off too).
  std::printf("%-12s %12s %12s %8s %12s %8s\n", "controller", "paper_s", "iso_c_s", "ratio",
              "iso-c-20_s", "ratio");
  for (const std::string controller : {"passive", "apid-smc"}) {
    sil::RunConfig cfg;
    cfg.scenario = *sil::builtin_scenario("nominal");
    cfg.controller = *sil::controller_variant(controller, 1.0 / 30.0);
    sil::RunConfig iso = cfg;
    iso.scenario.road.type = plant::RoadType::kIso8608;
    const double paper_s = median_wall_s(cfg, reps);
    const double iso_s = median_wall_s(iso, reps);
    sil::RunConfig road = cfg;
    road.scenario = *sil::builtin_scenario("iso-c-20");
    const double road_s = median_wall_s(road, reps);
    std::printf("%-12s %12.4f %12.4f %8.3f %12.4f %8.3f\n", controller.c_str(), paper_s, iso_s,
                iso_s / paper_s, road_s, road_s / paper_s);
  }
  return 0;
}

int bench_campaign(const std::string& scenario, std::uint64_t from, std::uint64_t to,
                   double duration_s) {
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t sims = 0;
  for (std::uint64_t seed = from; seed <= to; ++seed) {
    sil::RunOptions o;
    o.scenario = scenario;
    o.controller = "apid-smc";
    o.seed = seed;
    o.duration_s = duration_s;
    const sil::Experiment e = sil::resolve_experiment(o);
    const auto passive = sil::run_in_process(sil::passive_config(e));
    const auto run = sil::run_in_process(sil::run_config(e));
    if (!passive.finite || !run.finite)
      std::printf("warning: seed %llu diverged\n", static_cast<unsigned long long>(seed));
    sims += 2;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu simulations of %g s (%s, seeds %llu..%llu): wall %.3f s\n", sims, duration_s,
              scenario.c_str(), static_cast<unsigned long long>(from),
              static_cast<unsigned long long>(to), wall_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "campaign")
    return bench_campaign(argv[2], std::strtoull(argv[3], nullptr, 10),
                          std::strtoull(argv[4], nullptr, 10), std::strtod(argv[5], nullptr));
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 9;
  if (argc > 2 && std::string(argv[2]) == "roads") return bench_roads(reps);
  std::printf("%-20s %-12s %10s %10s %12s\n", "scenario", "controller", "median_s", "min_s",
              "x_real_time");
  for (const std::string controller : {"passive", "smc", "apid-smc"}) {
    for (const std::string scenario : {"nominal", "synchronous-faults"}) {
      sil::RunConfig cfg;
      cfg.scenario = *sil::builtin_scenario(scenario);
      cfg.controller = *sil::controller_variant(controller, 1.0 / 30.0);
      std::vector<double> wall;
      for (int i = 0; i < reps; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto result = sil::run_in_process(cfg);
        const auto t1 = std::chrono::steady_clock::now();
        if (!result.finite)
          std::printf("warning: %s/%s diverged\n", scenario.c_str(), controller.c_str());
        wall.push_back(std::chrono::duration<double>(t1 - t0).count());
      }
      std::sort(wall.begin(), wall.end());
      const double median = wall[wall.size() / 2];
      std::printf("%-20s %-12s %10.4f %10.4f %12.1f\n", scenario.c_str(), controller.c_str(),
                  median, wall.front(), cfg.scenario.duration_s / median);
    }
  }
  return 0;
}
