// Lockstep SIL over the in-memory CAN bus (bus/plant_link.hpp): every signal through the DBC codec.
#include <catch2/catch.hpp>

#include <sstream>
#include <vector>

#include "bus/plant_link.hpp"
#include "canlog/candump_log.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/metrics.hpp"

using namespace sftc;

namespace {
constexpr double kQuantizationBudget = 0.02;  // issue: metrics within 2 % of the direct run

sil::RunConfig config(const std::string& scenario) {
  sil::RunConfig c;
  c.scenario = *sil::builtin_scenario(scenario);
  c.controller = *sil::controller_variant("apid-smc", 1.0 / 30.0);
  return c;
}

void require_within_budget(const sil::Metrics& bus, const sil::Metrics& direct) {
  const auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  CHECK(rel(bus.heave.rms, direct.heave.rms) < kQuantizationBudget);
  CHECK(rel(bus.pitch.rms, direct.pitch.rms) < kQuantizationBudget);
  CHECK(rel(bus.roll.rms, direct.roll.rms) < kQuantizationBudget);
  CHECK(rel(bus.acc_heave.rms, direct.acc_heave.rms) < kQuantizationBudget);
  CHECK(rel(bus.acc_pitch.rms, direct.acc_pitch.rms) < kQuantizationBudget);
  CHECK(rel(bus.acc_roll.rms, direct.acc_roll.rms) < kQuantizationBudget);
  CHECK(rel(bus.heave.peak, direct.heave.peak) < kQuantizationBudget);
  CHECK(rel(bus.pitch.peak, direct.pitch.peak) < kQuantizationBudget);
  CHECK(rel(bus.roll.peak, direct.roll.peak) < kQuantizationBudget);
}
}  // namespace

// Property: quantization by the codec (and the ECU's INIT cycles) moves the nominal metrics < 2 %.
TEST_CASE("Lockstep over the in-memory bus keeps nominal metrics within 2 % of the direct run",
          "[bus]") {
  const auto cfg = config("nominal");
  const auto bus = sil::run_lockstep_in_process(cfg, nullptr);
  REQUIRE(bus.finite);
  require_within_budget(sil::compute_metrics(bus.trace),
                        sil::compute_metrics(sil::run_in_process(cfg).trace));
}

// Property: the same on the synchronous-fault schedule (seed 1), where ρ̂ crosses the bus.
TEST_CASE("Lockstep over the in-memory bus keeps synchronous-fault metrics within 2 %", "[bus]") {
  const auto cfg = config("synchronous-faults");
  const auto bus = sil::run_lockstep_in_process(cfg, nullptr);
  REQUIRE(bus.finite);
  require_within_budget(sil::compute_metrics(bus.trace),
                        sil::compute_metrics(sil::run_in_process(cfg).trace));
}

// Property: two lockstep runs are bit-identical (the bus adds no nondeterminism).
TEST_CASE("Lockstep over the in-memory bus is deterministic", "[bus]") {
  auto cfg = config("nominal");
  cfg.scenario.duration_s = 1.0;
  const auto a = sil::run_lockstep_in_process(cfg, nullptr);
  const auto b = sil::run_lockstep_in_process(cfg, nullptr);
  REQUIRE(a.trace.size() == b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) REQUIRE(a.trace[k].x == b.trace[k].x);
}

// Property: the bus log holds every frame of the run (per 1 ms SENSORS, SYNC, VALVE_CMD; per
// 10 ms ECU_STATUS) and reads back through the candump parser.
TEST_CASE("Lockstep bus log records every frame of the run", "[bus]") {
  auto cfg = config("nominal");
  cfg.scenario.duration_s = 1.0;
  std::stringstream log;
  sil::run_lockstep_in_process(cfg, &log);
  std::vector<sil::LoggedFrame> frames;
  std::string error;
  REQUIRE(sil::read_candump_log(log, "bus.log", frames, error));
  std::size_t sensors = 0, sync = 0, command = 0, status = 0;
  for (const auto& f : frames) {
    sensors += f.frame.id == 0x100;
    sync += f.frame.id == 0x040;
    command += f.frame.id == 0x110;
    status += f.frame.id == 0x300;
  }
  CHECK(sensors == 1001);
  CHECK(sync == 1001);
  CHECK(command == 1001);
  CHECK(status == 100);
}
