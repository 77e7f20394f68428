// Resimulation (replay/resim.hpp) on lockstep logs made in process: bit-identical on the
// unchanged log, and every kind of divergence found where it was put.
#include <catch2/catch.hpp>

#include <sstream>

#include "app/frame_builder.hpp"
#include "bus/plant_link.hpp"
#include "experiment/experiment.hpp"
#include "experiment/scenario.hpp"
#include "protocol/messages.hpp"
#include "replay/resim.hpp"

using namespace sftc;

namespace {

sil::Experiment experiment(const std::string& scenario, double duration_s) {
  sil::Scenario s = *sil::builtin_scenario(scenario);
  s.duration_s = duration_s;
  return sil::make_experiment(s, "apid-smc", 2, 1.0 / 30.0, 1e-3, {});
}

std::vector<sil::LoggedFrame> lockstep_log(const sil::Experiment& e) {
  std::stringstream text;
  sil::run_lockstep_in_process(sil::run_config(e), &text);
  std::vector<sil::LoggedFrame> frames;
  std::string error;
  REQUIRE(sil::read_candump_log(text, "bus.log", frames, error));
  return frames;
}

const replay::SignalDeviation& signal(const replay::ResimReport& r, const std::string& name) {
  for (const auto& s : r.signals) {
    if (s.signal == name) return s;
  }
  FAIL("no signal " << name);
  return r.signals.front();
}

/// The index of the n-th frame with this id.
std::size_t nth(const std::vector<sil::LoggedFrame>& log, std::uint32_t id, std::size_t n) {
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (log[i].frame.id == id && n-- == 0) return i;
  }
  FAIL("too few frames");
  return 0;
}

}  // namespace

// Property: a lockstep log resimulates bit-identically, nominal and with synchronous faults.
TEST_CASE("resim of an in-process lockstep log is bit-identical", "[replay][resim]") {
  for (const char* scenario : {"nominal", "synchronous-faults"}) {
    INFO(scenario);
    const auto e = experiment(scenario, 2.0);
    const auto log = lockstep_log(e);
    replay::ResimOptions o;
    const auto r = replay::resimulate(log, e.params, o);
    CHECK(r.cycles == 2001);
    CHECK(r.logged_commands == 2001);
    CHECK(r.produced_commands == 2001);
    CHECK(r.logged_status == 200);
    CHECK(r.produced_status == 200);
    CHECK(r.bit_identical());
    CHECK_FALSE(r.beyond_tolerance());
    CHECK_FALSE(r.first_divergence_s.has_value());
    for (const auto& s : r.signals) CHECK(s.max_abs == 0);
  }
}

// Property: a changed command is found at its log time with its size; the tolerance decides.
TEST_CASE("resim finds a changed VALVE_CMD signal at its time", "[replay][resim]") {
  const auto e = experiment("nominal", 1.0);
  auto log = lockstep_log(e);
  const std::size_t i = nth(log, protocol::dbc::kValveCommand.can_id, 500);
  protocol::ValveCommandFrame cmd;
  std::uint8_t alive = 0;
  REQUIRE(protocol::decode(log[i].frame.data.data(), log[i].frame.len, cmd, alive) ==
          protocol::CodecStatus::kOk);
  cmd.spool_cmd_m[2] += 3 * 5e-6F;  // three steps of the 5 um resolution
  protocol::encode(cmd, alive, log[i].frame.data.data(), log[i].frame.data.size());
  const double t = static_cast<double>(log[i].time_ns - log.front().time_ns) * 1e-9;

  replay::ResimOptions o;
  auto r = replay::resimulate(log, e.params, o);
  CHECK_FALSE(r.bit_identical());
  CHECK(r.beyond_tolerance());
  REQUIRE(r.first_divergence_s.has_value());
  CHECK(*r.first_divergence_s == Approx(t));
  CHECK(r.first_divergence == "CMD_SpoolRr");
  const auto& rr = signal(r, "CMD_SpoolRr");
  CHECK(rr.max_abs == Approx(15e-6).epsilon(1e-3));
  CHECK(rr.time_of_max_s == Approx(t));
  CHECK(signal(r, "CMD_SpoolFr").max_abs == 0);
  CHECK(r.identical + 1 == r.compared);

  o.tolerance_lsb = 3;
  CHECK_FALSE(replay::resimulate(log, e.params, o).beyond_tolerance());
  o.tolerance_lsb = 2;
  CHECK(replay::resimulate(log, e.params, o).beyond_tolerance());
  o.tolerance_lsb = 0;
  o.tolerance_abs["CMD_SpoolRr"] = 2e-5;
  CHECK_FALSE(replay::resimulate(log, e.params, o).beyond_tolerance());
}

// Property: a missing frame is a count mismatch (and beyond any tolerance).
TEST_CASE("resim reports a missing ECU_STATUS frame", "[replay][resim]") {
  const auto e = experiment("nominal", 1.0);
  auto log = lockstep_log(e);
  log.erase(log.begin() +
            static_cast<std::ptrdiff_t>(nth(log, protocol::dbc::kEcuStatus.can_id, 99)));
  replay::ResimOptions o;
  o.tolerance_lsb = 1e9;
  const auto r = replay::resimulate(log, e.params, o);
  CHECK(r.count_mismatch == "ECU_STATUS: 99 in the log, 100 resimulated");
  CHECK(r.beyond_tolerance());
  CHECK(r.first_divergence == "ECU_STATUS frame count");
}

// Property: other controller settings than the log's diverge (the comparison is not vacuous).
TEST_CASE("resim with other controller gains diverges", "[replay][resim]") {
  const auto e = experiment("nominal", 1.0);
  const auto log = lockstep_log(e);
  sil::Scenario s = e.scenario;
  const auto other = sil::make_experiment(s, "smc", 2, 1.0 / 30.0, 1e-3, {});
  replay::ResimOptions o;
  const auto r = replay::resimulate(log, other.params, o);
  CHECK(r.beyond_tolerance());
  REQUIRE(r.first_divergence_s.has_value());
  CHECK(signal(r, "CMD_SpoolFr").max_abs > 0);
}
