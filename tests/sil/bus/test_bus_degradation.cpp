// Degradation over a real bus: sftc-sil runs plant and ECU as processes with sftc-can-proxy
// between them injecting each fault, and the ECU's status frames on the bus must show the state
// machine reacting (rejected and counted, hold, DEGRADED, SAFE with the valves closed, back to
// ACTIVE) while the body stays bounded. The bus is udp:PORT here; set SFTC_TEST_BUS=vcan0 to run
// the same cases on SocketCAN (tools/vcan-vm.py does, inside its VM; there SFTC_SIL_EXE and
// SFTC_TEST_WORKDIR replace the build-tree paths).
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "canlog/candump_log.hpp"
#include "experiment/trace.hpp"
#include "protocol/messages.hpp"
#include "protocol/suspension_dbc.hpp"

using namespace sftc;

namespace {

struct Status {
  double t_s;
  protocol::EcuMode mode;
  std::uint16_t flags, rejected;
};

struct BusRun {
  int exit_code = -1;
  std::vector<Status> status;
  std::vector<std::pair<double, std::array<float, 4>>> commands;  ///< time, spool [m]
  std::vector<std::array<bool, 4>> bypasses;  ///< each command's bypass bits (same order)
  sil::Trace trace;
  double max_heave_m = 0;
};

std::string test_bus() {
  if (const char* b = std::getenv("SFTC_TEST_BUS")) return b;
  static int next = 0;  // a fresh range per run: a slow child of the last run cannot interfere
  return "udp:" + std::to_string(43000 + (getpid() % 500) * 40 + 8 * (next++ % 5));
}

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : fallback;
}

BusRun run_with(const std::vector<std::string>& faults, double duration_s = 2.0) {
  const std::string dir =
      env_or("SFTC_TEST_WORKDIR", SFTC_TEST_WORKDIR) + "/degradation-" + std::to_string(getpid());
  std::string cmd = env_or("SFTC_SIL_EXE", SFTC_SIL_EXE) +
                    " run --scenario nominal --controller apid-smc --duration " +
                    std::to_string(duration_s) + " --bus " + test_bus() + " --out " + dir;
  for (const auto& f : faults) cmd += " --inject " + f;
  cmd += " >" + dir + ".out 2>&1";
  BusRun r;
  r.exit_code = std::system(cmd.c_str());
  std::ifstream log(dir + "/bus.log");
  std::vector<sil::LoggedFrame> frames;
  std::string error;
  REQUIRE(sil::read_candump_log(log, dir + "/bus.log", frames, error));
  if (frames.empty()) return r;
  const double t0 = static_cast<double>(frames.front().time_us());
  for (const auto& lf : frames) {
    const double t = (static_cast<double>(lf.time_us()) - t0) * 1e-6;
    std::uint8_t alive = 0;
    if (lf.frame.id == protocol::dbc::kEcuStatus.can_id) {
      protocol::EcuStatusFrame s;
      REQUIRE(protocol::decode(lf.frame.data.data(), lf.frame.len, s, alive) ==
              protocol::CodecStatus::kOk);
      r.status.push_back({t, s.mode, s.fault_flags, s.rejected_frames});
    } else if (lf.frame.id == protocol::dbc::kValveCommand.can_id) {
      protocol::ValveCommandFrame c;
      if (protocol::decode(lf.frame.data.data(), lf.frame.len, c, alive) ==
          protocol::CodecStatus::kOk) {
        r.commands.emplace_back(t, c.spool_cmd_m);
        r.bypasses.push_back(c.bypass_open);
      }
    }
  }
  std::ifstream trace(dir + "/trace.csv");
  const std::string trace_error = sil::read_trace_csv(trace, dir + "/trace.csv", r.trace);
  if (!trace_error.empty()) {  // say why the run left no trace: its own output
    std::ifstream out(dir + ".out");
    std::ostringstream text;
    text << out.rdbuf();
    INFO(trace_error << "\nexit " << r.exit_code << ", output:\n" << text.str());
    REQUIRE(trace_error.empty());
  }
  for (const auto& row : r.trace) r.max_heave_m = std::max(r.max_heave_m, std::abs(row.x[0]));
  return r;
}

bool saw_mode(const BusRun& r, protocol::EcuMode m) {
  for (const auto& s : r.status) {
    if (s.mode == m) return true;
  }
  return false;
}
std::uint16_t all_flags(const BusRun& r) {
  std::uint16_t f = 0;
  for (const auto& s : r.status) f = static_cast<std::uint16_t>(f | s.flags);
  return f;
}
/// The modes in the order they first appear after start-up (repeats collapsed).
std::vector<protocol::EcuMode> mode_sequence(const BusRun& r) {
  std::vector<protocol::EcuMode> seq;
  for (const auto& s : r.status) {
    if (seq.empty() || seq.back() != s.mode) seq.push_back(s.mode);
  }
  return seq;
}
constexpr double kBodyBound_m = 0.05;  // passive nominal peaks at 0.036 m

}  // namespace

TEST_CASE("A sensor gap within the hold budget keeps the ECU ACTIVE", "[bus][degradation]") {
  // Property: 2 missing SENSORS frames (N = 3 may stand in) never leave ACTIVE, but are reported.
  const BusRun r = run_with({"drop:sensors@1000-1001"});
  REQUIRE(r.exit_code == 0);
  REQUIRE_FALSE(r.status.empty());
  CHECK_FALSE(saw_mode(r, protocol::EcuMode::kDegraded));
  CHECK_FALSE(saw_mode(r, protocol::EcuMode::kSafe));
  CHECK((all_flags(r) & protocol::kFaultSensorTimeout) != 0);
  CHECK(r.max_heave_m < kBodyBound_m);
}

TEST_CASE("A long sensor gap goes DEGRADED, then SAFE with closed valves, then back to ACTIVE",
          "[bus][degradation][vm]") {
  // Property: 80 missing frames: ACTIVE → DEGRADED → SAFE (spools 0, every bypass commanded open:
  // a car that has them fails to passive, this one ignores the bits) → ACTIVE after M good ones,
  // with the bypasses closed again.
  const BusRun r = run_with({"drop:sensors@600-679"});
  REQUIRE(r.exit_code == 0);
  const auto seq = mode_sequence(r);
  const std::vector<protocol::EcuMode> expected{
      protocol::EcuMode::kActive, protocol::EcuMode::kDegraded, protocol::EcuMode::kSafe,
      protocol::EcuMode::kActive};
  std::vector<protocol::EcuMode> after_init;
  for (auto m : seq) {
    if (m != protocol::EcuMode::kInit) after_init.push_back(m);
  }
  CHECK(after_init == expected);
  // In SAFE every valve command is zero (the status frame lags by up to one status period).
  double safe_from = -1, safe_to = -1;
  for (const auto& s : r.status) {
    if (s.mode == protocol::EcuMode::kSafe && safe_from < 0) safe_from = s.t_s;
    if (s.mode == protocol::EcuMode::kSafe) safe_to = s.t_s;
  }
  REQUIRE(safe_from >= 0);
  int checked = 0;
  for (std::size_t k = 0; k < r.commands.size(); ++k) {
    const auto& [t, spool] = r.commands[k];
    if (t > safe_from && t < safe_to) {
      for (float u : spool) REQUIRE(u == 0.0F);
      for (bool open : r.bypasses[k]) REQUIRE(open);
      ++checked;
    }
  }
  CHECK(checked > 0);
  REQUIRE_FALSE(r.bypasses.empty());
  for (bool open : r.bypasses.back()) CHECK_FALSE(open);  // ACTIVE again
  CHECK(r.max_heave_m < kBodyBound_m);
}

TEST_CASE("Corrupted sensor frames are rejected, counted and flagged", "[bus][degradation][vm]") {
  // Property: 10 frames with a flipped bit: the status frame's rejected count grows by ≥ 10, the
  // bad-CRC flag is raised, the ECU degrades and then recovers to ACTIVE.
  const BusRun r = run_with({"crc:sensors@800-809"});
  REQUIRE(r.exit_code == 0);
  REQUIRE_FALSE(r.status.empty());
  CHECK(r.status.back().rejected >= 10);
  CHECK((all_flags(r) & protocol::kFaultSensorBadCrc) != 0);
  CHECK(saw_mode(r, protocol::EcuMode::kDegraded));
  CHECK(r.status.back().mode == protocol::EcuMode::kActive);
  CHECK(r.max_heave_m < kBodyBound_m);
}

TEST_CASE("Repeated and jumping alive counters are rejected and flagged", "[bus][degradation]") {
  // Property: a repeated counter (stale frame) and a jump of 5 both raise the counter flag.
  const BusRun r = run_with({"repeat:sensors@700-701", "jump:sensors@1200"});
  REQUIRE(r.exit_code == 0);
  CHECK((all_flags(r) & protocol::kFaultSensorCounter) != 0);
  CHECK(r.status.back().rejected >= 3);
  CHECK(r.status.back().mode == protocol::EcuMode::kActive);
  CHECK(r.max_heave_m < kBodyBound_m);
}

TEST_CASE("Out-of-range sensor values with a valid CRC are rejected and flagged",
          "[bus][degradation]") {
  // Property: a pressure past the DBC maximum is refused by the range check, not used.
  const BusRun r = run_with({"range:sensors@900-904"});
  REQUIRE(r.exit_code == 0);
  CHECK((all_flags(r) & protocol::kFaultSensorOutOfRange) != 0);
  CHECK(r.status.back().rejected >= 5);
  CHECK(r.max_heave_m < kBodyBound_m);
}

TEST_CASE("Late sensor frames are not used as fresh", "[bus][degradation]") {
  // Property: frames held back one cycle arrive after their successor: flagged as a timeout (the
  // cycle had none) or a counter fault (out of order), and the ECU stays in control.
  const BusRun r = run_with({"delay:sensors@1000-1004"});
  REQUIRE(r.exit_code == 0);
  CHECK((all_flags(r) & (protocol::kFaultSensorTimeout | protocol::kFaultSensorCounter)) != 0);
  CHECK(r.status.back().mode == protocol::EcuMode::kActive);
  CHECK(r.max_heave_m < kBodyBound_m);
}

TEST_CASE("When valve commands stop the plant holds the last one, then closes the spools",
          "[bus][degradation]") {
  // Property: commands dropped from cycle 1000 on: the applied spool command is held for 3
  // periods and is zero from then on; the body stays bounded (passive).
  const BusRun r = run_with({"drop:command@1000-end"}, 1.5);
  REQUIRE(r.exit_code == 0);
  REQUIRE(r.trace.size() > 1400);
  bool nonzero_before = false;
  for (const auto& row : r.trace) {
    if (row.t_s > 0.9 && row.t_s < 0.999) {
      for (double u : row.spool_cmd_m) nonzero_before = nonzero_before || u != 0.0;
    }
    if (row.t_s > 1.0045) {
      for (double u : row.spool_cmd_m) REQUIRE(u == 0.0);
    }
  }
  CHECK(nonzero_before);
  // Closed spools lock the struts: the body rides the road, bounded but not isolated.
  CHECK(r.max_heave_m < 2 * kBodyBound_m);
}
