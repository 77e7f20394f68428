// Runs side by side (a campaign worker's pairs, issue 15): each run's rows, metrics and ride
// results against those of the same run alone.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "experiment/experiment.hpp"
#include "experiment/simulation.hpp"
#include "experiment/trace.hpp"
#include "plant/road_samples.hpp"

using namespace sftc;

namespace {

constexpr double kTau_s = 1.0 / 30.0;
constexpr double kPeriod_s = 1e-3;

sil::RunConfig config(const std::string& scenario, const std::string& controller,
                      std::uint64_t seed, double duration_s, bool bypass = false) {
  sil::Scenario s = *sil::builtin_scenario(scenario);
  s.duration_s = duration_s;
  s.plant.bypass.enabled = bypass;
  return sil::run_config(sil::make_experiment(s, controller, seed, kTau_s, kPeriod_s, {}));
}

/// Every field of every row, bit for bit (NaN references included).
bool same_bits(const sil::Trace& a, const sil::Trace& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(sil::TraceRow)) == 0);
}

static_assert(std::is_trivially_copyable_v<sil::TraceRow> &&
                  std::is_trivially_copyable_v<sil::Metrics> &&
                  std::is_trivially_copyable_v<sil::RideResults>,
              "compared byte for byte");

/// The same bytes: the property is bit-identity (a NaN equals its own bits, −0 is not +0).
template <typename T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;  // NOLINT(bugprone-suspicious-memory-comparison)
}

void check_same_run(const sil::RunResult& paired, const sil::RunResult& alone) {
  CHECK(same_bits(paired.trace, alone.trace));
  CHECK(same_bytes(paired.metrics, alone.metrics));
  CHECK(paired.rows == alone.rows);
  CHECK(paired.finite == alone.finite);
  REQUIRE(paired.ride.has_value() == alone.ride.has_value());
  if (paired.ride) CHECK(same_bytes(*paired.ride, *alone.ride));
}

}  // namespace

TEST_CASE("Two runs side by side give each the bits of its run alone", "[simulation][batch]") {
  // Property: run_in_process_side_by_side returns, for either run, the trace, metrics and ride
  // results of run_in_process on it, bit for bit: different vehicles, controllers and lengths (the
  // longer goes on alone), two roads, one road's samples shared as a campaign cell shares them.
  struct Pair {
    sil::RunConfig a, b;
  };
  std::vector<Pair> pairs{
      {config("uncertain", "apid-smc", 3, 1.0), config("uncertain", "smc", 4, 1.0)},
      {config("iso-c-20", "passive", 5, 0.8), config("iso-c-20", "conventional", 5, 0.5)},
      {config("iso-b-20", "smc", 6, 0.6), config("nominal", "apid-smc", 1, 0.6)},
  };
  auto samples = std::make_shared<plant::RoadSamples>();
  sil::sample_road(pairs[1].a, *samples);
  pairs[1].a.road_samples = samples;
  pairs[1].b.road_samples = samples;
  for (const Pair& p : pairs) {
    CAPTURE(p.a.scenario.name, p.b.scenario.name);
    const auto [a, b] = sil::run_in_process_side_by_side(p.a, p.b);
    check_same_run(a, sil::run_in_process(p.a));
    check_same_run(b, sil::run_in_process(p.b));
  }
}

TEST_CASE("A run whose bypass opens mid-pair keeps the bits of its run alone",
          "[simulation][batch]") {
  // Property: a dead corner's bypass opens while its partner still runs (that plant's steps then
  // leave the pair for the exponential integrator), and both runs keep their bits.
  const sil::RunConfig bypass = config("fault-rl", "apid-smc", 7, 0.9, true);
  const sil::RunConfig partner = config("synchronous-faults", "apid-smc", 1, 0.9);
  const auto [a, b] = sil::run_in_process_side_by_side(bypass, partner);
  // The bypass latch opens once ρ̂ of the dead corner is below bypass_below.
  const double below = static_cast<double>(bypass.controller.faults.bypass_below);
  double opened_s = -1.0;
  for (const sil::TraceRow& row : a.trace) {
    if (row.rho_hat[3] < below) {
      opened_s = row.t_s;
      break;
    }
  }
  CHECK(opened_s > 0.0);
  CHECK(opened_s < 0.8);
  check_same_run(a, sil::run_in_process(bypass));
  check_same_run(b, sil::run_in_process(partner));
}

TEST_CASE("A cancelled run side by side stops as it does alone and leaves its partner whole",
          "[simulation][batch]") {
  // Property: a run whose cancel flag is set stops at its first control period with the rows of
  // its cancelled run alone; its partner runs to its end with its own bits.
  const std::atomic<bool> cancel{true};
  sil::RunConfig cancelled = config("uncertain", "apid-smc", 8, 0.5);
  cancelled.cancel = &cancel;
  const sil::RunConfig partner = config("uncertain", "apid-smc", 9, 0.5);
  const auto [a, b] = sil::run_in_process_side_by_side(cancelled, partner);
  const sil::RunResult alone = sil::run_in_process(cancelled);
  CHECK(a.rows == alone.rows);
  CHECK(a.rows < b.rows);
  check_same_run(a, alone);
  check_same_run(b, sil::run_in_process(partner));
}

TEST_CASE("A streamed run side by side hands out the rows of its stored run alone",
          "[simulation][batch]") {
  // Property: with on_row set on one run of the pair, that run keeps no row and hands out
  // exactly the rows its stored run alone has; the other run keeps its trace.
  const sil::RunConfig stored = config("uncertain", "apid-smc", 11, 0.7);
  sil::Trace handed;
  sil::RunConfig streamed = stored;
  streamed.on_row = [&handed](const sil::TraceRow& row) { handed.push_back(row); };
  const sil::RunConfig other = config("nominal", "apid-smc", 1, 0.7);
  const auto [s, o] = sil::run_in_process_side_by_side(streamed, other);
  const sil::RunResult alone = sil::run_in_process(stored);
  CHECK(s.trace.empty());
  CHECK(s.rows == alone.trace.size());
  CHECK(same_bits(handed, alone.trace));
  CHECK(same_bytes(s.metrics, alone.metrics));
  CHECK(same_bits(o.trace, sil::run_in_process(other).trace));
}
