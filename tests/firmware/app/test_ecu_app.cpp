// The ECU application (firmware/app/ecu_app.hpp) driven over the in-memory bus: a "plant"
// endpoint sends SENSORS + SYNC each cycle, the ECU answers VALVE_CMD (and ECU_STATUS every 10th
// cycle); E2E, range checks and the link supervisor decide what the ECU commands.
#include <catch2/catch.hpp>

#include <cstdint>

#include "app/ecu_app.hpp"
#include "app/lockstep_ecu.hpp"
#include "hal/inmemory/in_memory_bus.hpp"
#include "hal/inmemory/stepped_clock.hpp"
#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"
#include "protocol/signal.hpp"

namespace {

namespace proto = sftc::protocol;
namespace dbc = sftc::protocol::dbc;
using sftc::hal::CanFrame;
using sftc::hal::CanPort;
using sftc::hal::ErrorCode;
using sftc::protocol::EcuMode;

constexpr std::uint64_t kPeriodUs = 1000;
constexpr std::uint32_t kStatusEvery = 10;  // ECU_STATUS cycle time 10 ms at a 1 ms period
constexpr std::uint32_t kHoldCycles = 3;    // SupervisorConfig{} defaults
constexpr std::uint32_t kDegradedCycles = 50;
constexpr std::uint32_t kRecoverCycles = 10;
constexpr std::uint32_t kSafeAfter = kHoldCycles + kDegradedCycles + 1;  // first SAFE cycle
constexpr std::size_t kCorruptByte = 5;                                  // a data byte
constexpr std::uint8_t kCorruptMask = 0x10U;

CanFrame frame_for(const proto::FrameDescriptor& d) {
  CanFrame f;
  f.id = d.can_id;
  f.fd = d.is_fd;
  f.brs = d.is_fd;
  f.len = d.length_bytes;
  return f;
}

/// A plausible, in-range measurement (static load pressures, small body motion).
proto::SensorFrame nominal_sensors() {
  proto::SensorFrame s;
  s.pressure_pa = {2.0e6F, 2.0e6F, 1.8e6F, 1.8e6F};
  s.heave_m = 0.001F;
  s.pitch_rad = -0.002F;
  s.roll_rad = 0.001F;
  return s;
}

/// What the plant puts on the bus in one cycle.
enum class Sensors { kGood, kCorrupt, kMissing, kOutOfRange };

/// What the plant saw of one ECU cycle.
struct CycleResult {
  bool got_command = false;
  std::uint8_t command_alive = 0xFF;
  proto::ValveCommandFrame command;
  bool got_status = false;
  proto::EcuStatusFrame status;
};

class Rig {
 public:
  Rig()
      : bus_(clock_),
        plant_(*bus_.attach(false)),
        ecu_port_(*bus_.attach(false)),
        ecu_(sftc::fw::ControllerParams{}, sftc::app::SupervisorConfig{}),
        lockstep_(ecu_, kPeriodUs) {}

  /// One lockstep cycle at `step`: SENSORS (as `kind`, alive `sensor_alive`) then SYNC(step);
  /// the ECU runs on its queue; the plant endpoint is drained and decoded.
  CycleResult cycle(std::uint32_t step, Sensors kind, std::uint8_t sensor_alive) {
    if (kind != Sensors::kMissing)
      REQUIRE(plant_.send(sensor_frame(kind, sensor_alive)) == ErrorCode::kOk);
    CanFrame sync = frame_for(dbc::kSync);
    REQUIRE(proto::encode(proto::SyncFrame{step}, alive_of(step), sync.data.data(),
                          sync.data.size()) == proto::CodecStatus::kOk);
    REQUIRE(plant_.send(sync) == ErrorCode::kOk);

    lockstep_.service(ecu_port_);
    CanFrame f;
    CycleResult r;
    while (plant_.receive(f) == ErrorCode::kOk) {
      std::uint8_t alive = 0;
      if (f.id == dbc::kValveCommand.can_id) {
        REQUIRE(proto::decode(f.data.data(), f.len, r.command, alive) == proto::CodecStatus::kOk);
        r.got_command = true;
        r.command_alive = alive;
      } else if (f.id == dbc::kEcuStatus.can_id) {
        REQUIRE(proto::decode(f.data.data(), f.len, r.status, alive) == proto::CodecStatus::kOk);
        r.got_status = true;
      }
    }
    return r;
  }

  /// The usual cycle: sensor alive counter = step mod 16.
  CycleResult cycle(std::uint32_t step, Sensors kind = Sensors::kGood) {
    return cycle(step, kind, alive_of(step));
  }

  const sftc::app::EcuApp& ecu() const { return ecu_; }

  static std::uint8_t alive_of(std::uint32_t step) { return static_cast<std::uint8_t>(step % 16U); }

 private:
  static CanFrame sensor_frame(Sensors kind, std::uint8_t alive) {
    CanFrame f = frame_for(dbc::kSensors);
    REQUIRE(proto::encode(nominal_sensors(), alive, f.data.data(), f.data.size()) ==
            proto::CodecStatus::kOk);
    if (kind == Sensors::kCorrupt) {
      f.data[kCorruptByte] = static_cast<std::uint8_t>(f.data[kCorruptByte] ^ kCorruptMask);
    } else if (kind == Sensors::kOutOfRange) {
      // The semantic fault of a CRC-recomputing sender: FR pressure one raw step above +40 MPa
      // (encode cannot produce it, it clamps), then a valid CRC over the result.
      const proto::SignalDescriptor& p = dbc::kSensorSignals[dbc::sensor_signal::kPressureFr];
      REQUIRE(proto::write_raw(p, proto::raw_max(p) + 1, f.data.data(), f.len));
      REQUIRE(proto::e2e_protect(dbc::kSensors.data_id, alive, f.data.data(), f.len));
    }
    return f;
  }

  sftc::hal::SteppedClock clock_;
  sftc::hal::InMemoryBus bus_;
  CanPort& plant_;
  CanPort& ecu_port_;
  sftc::app::EcuApp ecu_;
  sftc::app::LockstepEcu lockstep_;
};

bool spools_exactly_zero(const proto::ValveCommandFrame& c) {
  for (const float s : c.spool_cmd_m) {
    if (s != 0.0F) return false;
  }
  return true;
}

bool all_bypasses(const proto::ValveCommandFrame& c, bool open) {
  for (const bool b : c.bypass_open) {
    if (b != open) return false;
  }
  return true;
}

/// Runs `n` good cycles from `step` on; returns the next step.
std::uint32_t run_good(Rig& rig, std::uint32_t step, std::uint32_t n) {
  for (std::uint32_t k = 0; k < n; ++k) rig.cycle(step++);
  return step;
}

}  // namespace

// Property: with every frame good the ECU is ACTIVE from its first cycle, sends one VALVE_CMD
// per cycle whose alive counter is the SYNC step mod 16, and ECU_STATUS every 10th cycle with
// the mode and ρ̂ in [0, 1].
TEST_CASE("ECU on good frames is ACTIVE, commands every cycle and reports every 10th",
          "[ecu_app]") {
  constexpr std::uint32_t kFirstStep = 5;  // not 0: the counter follows the step, not the cycle
  constexpr std::uint32_t kCycles = 40;
  Rig rig;
  std::uint32_t status_frames = 0;
  for (std::uint32_t n = 1; n <= kCycles; ++n) {
    const std::uint32_t step = kFirstStep + n - 1;
    const CycleResult r = rig.cycle(step);
    CHECK(rig.ecu().mode() == EcuMode::kActive);
    REQUIRE(r.got_command);
    CHECK(r.command_alive == Rig::alive_of(step));
    CHECK(r.got_status == (n % kStatusEvery == 0));
    if (r.got_status) {
      ++status_frames;
      CHECK(r.status.mode == EcuMode::kActive);
      CHECK(r.status.rejected_frames == 0);
      for (const float rho : r.status.effectiveness) {
        CHECK(rho >= 0.0F);
        CHECK(rho <= 1.0F);
      }
    }
  }
  CHECK(status_frames == kCycles / kStatusEvery);
  CHECK(rig.ecu().counters().sensor_frames == kCycles);
  CHECK(rig.ecu().counters().commands_sent == kCycles);
  CHECK(rig.ecu().counters().missed_cycles == 0);
  CHECK(rig.ecu().counters().send_failures == 0);
}

// Property: corrupted SENSORS frames are each counted as bad CRC; the ECU holds for 3 cycles
// (ACTIVE), is DEGRADED from the 4th, SAFE after 3 + 50 with the spools commanded exactly 0, every
// bypass commanded open (fail to passive) and ECU_STATUS reporting SAFE with the bad-CRC flag; the
// bypasses stay closed before SAFE and again once 10 accepted cycles bring it back to ACTIVE.
TEST_CASE(
    "ECU degrades on corrupted sensor frames, goes SAFE with closed spools and open bypasses, "
    "recovers",
    "[ecu_app]") {
  Rig rig;
  std::uint32_t step = run_good(rig, 0, 1);  // step 0 ends INIT
  REQUIRE(rig.ecu().mode() == EcuMode::kActive);

  bool saw_safe_status = false;
  bool degraded_commanded = false;  // so "exactly 0 in SAFE" is not the controller's own output
  for (std::uint32_t bad = 1; bad <= kSafeAfter + kStatusEvery; ++bad) {
    const CycleResult r = rig.cycle(step++, Sensors::kCorrupt);
    CHECK(rig.ecu().counters().bad_crc == bad);
    if (bad <= kHoldCycles) {
      CHECK(rig.ecu().mode() == EcuMode::kActive);
    } else if (bad < kSafeAfter) {
      CHECK(rig.ecu().mode() == EcuMode::kDegraded);
      degraded_commanded = degraded_commanded || (r.got_command && !spools_exactly_zero(r.command));
      if (r.got_command) CHECK(all_bypasses(r.command, false));
    } else {
      CHECK(rig.ecu().mode() == EcuMode::kSafe);
      REQUIRE(r.got_command);
      CHECK(spools_exactly_zero(r.command));
      CHECK(all_bypasses(r.command, true));
    }
    if (r.got_status && rig.ecu().mode() == EcuMode::kSafe) {
      saw_safe_status = true;
      CHECK(r.status.mode == EcuMode::kSafe);
      CHECK((r.status.fault_flags & proto::kFaultSensorBadCrc) != 0);
      CHECK((r.status.fault_flags & proto::kFaultSensorTimeout) != 0);
    }
  }
  CHECK(saw_safe_status);
  CHECK(degraded_commanded);
  CHECK(rig.ecu().counters().sensor_frames == 1);

  // Recovery. The outage advanced the plant's counter by 65 (≡ 1 mod 16), so the first good frame
  // is an accepted +1 step for the E2E checker here; every good cycle counts toward recovery.
  const std::uint32_t bad_counter_before = rig.ecu().counters().bad_counter;
  for (std::uint32_t good = 1; good <= kRecoverCycles; ++good) {
    rig.cycle(step++);
    CHECK(rig.ecu().mode() == (good < kRecoverCycles ? EcuMode::kSafe : EcuMode::kActive));
  }
  CHECK(rig.ecu().counters().bad_counter == bad_counter_before);
  const CycleResult r = rig.cycle(step++);
  CHECK(rig.ecu().mode() == EcuMode::kActive);
  CHECK(r.got_command);
  CHECK(all_bypasses(r.command, false));
}

// Property: after an outage of any length the first intact SENSORS frame is accepted (the E2E
// counter history restarts once the frame has expired), so recovery to ACTIVE takes M cycles.
TEST_CASE("ECU accepts the first sensor frame after an outage and recovers in M cycles",
          "[ecu_app]") {
  constexpr std::uint32_t kOutage = 60;  // 61 counter steps ≡ 13 mod 16: beyond max delta 2
  Rig rig;
  std::uint32_t step = run_good(rig, 0, 1);
  for (std::uint32_t k = 0; k < kOutage; ++k) rig.cycle(step++, Sensors::kCorrupt);
  REQUIRE(rig.ecu().mode() == EcuMode::kSafe);
  for (std::uint32_t good = 1; good <= kRecoverCycles; ++good) {
    rig.cycle(step++);
    CHECK(rig.ecu().mode() == (good < kRecoverCycles ? EcuMode::kSafe : EcuMode::kActive));
  }
  CHECK(rig.ecu().counters().bad_counter == 0);
}

// Property: a repeated alive counter (a stale duplicate) is rejected as bad counter and the cycle
// counts as missed; the next counter step of +2 is still accepted.
TEST_CASE("ECU rejects a repeated sensor alive counter", "[ecu_app]") {
  Rig rig;
  std::uint32_t step = run_good(rig, 0, 3);                  // counters 0, 1, 2 accepted
  rig.cycle(step, Sensors::kGood, Rig::alive_of(step - 1));  // 2 again
  ++step;
  CHECK(rig.ecu().counters().bad_counter == 1);
  CHECK(rig.ecu().counters().missed_cycles == 1);
  CHECK(rig.ecu().counters().sensor_frames == 3);
  CHECK(rig.ecu().mode() == EcuMode::kActive);
  rig.cycle(step++);  // 4 after 2: one frame lost, accepted
  CHECK(rig.ecu().counters().bad_counter == 1);
  CHECK(rig.ecu().counters().sensor_frames == 4);
}

// Property: a counter jump beyond the max delta of 2 (here 3 and 5) is rejected as bad counter,
// reported once, and the checker re-synchronises on it (the next +1 is accepted).
TEST_CASE("ECU rejects a sensor alive counter jump beyond 2", "[ecu_app]") {
  constexpr std::uint8_t kJumpSmall = 3;
  constexpr std::uint8_t kJumpLarge = 5;
  constexpr std::uint8_t kLastAccepted = 2;
  Rig rig;
  std::uint32_t step = run_good(rig, 0, kLastAccepted + 1U);

  std::uint8_t alive = kLastAccepted + kJumpSmall;
  rig.cycle(step++, Sensors::kGood, alive);
  CHECK(rig.ecu().counters().bad_counter == 1);
  rig.cycle(step++, Sensors::kGood, ++alive);  // re-synchronised: +1 accepted
  CHECK(rig.ecu().counters().bad_counter == 1);
  CHECK(rig.ecu().counters().sensor_frames == kLastAccepted + 2U);

  alive = static_cast<std::uint8_t>((alive + kJumpLarge) % 16U);
  rig.cycle(step++, Sensors::kGood, alive);
  CHECK(rig.ecu().counters().bad_counter == 2);
  CHECK(rig.ecu().counters().sensor_frames == kLastAccepted + 2U);
  rig.cycle(step++, Sensors::kGood, static_cast<std::uint8_t>((alive + 1U) % 16U));
  CHECK(rig.ecu().counters().bad_counter == 2);
  CHECK(rig.ecu().counters().sensor_frames == kLastAccepted + 3U);
  CHECK(rig.ecu().counters().bad_crc == 0);
  CHECK(rig.ecu().mode() == EcuMode::kActive);
}

// Property: encode cannot send a 60 MPa pressure (it reports kOutOfRange and clamps to 40 MPa,
// which the ECU accepts as an ordinary frame); a frame with a valid CRC whose raw pressure lies
// beyond the DBC range is counted as out of range, flagged in ECU_STATUS and not used.
TEST_CASE("ECU counts a sensor frame with a value beyond its DBC range as out of range",
          "[ecu_app]") {
  constexpr float kPressureBeyondRange = 60.0e6F;
  constexpr float kPressureLimit = 40.0e6F;
  proto::SensorFrame s = nominal_sensors();
  s.pressure_pa[0] = kPressureBeyondRange;
  std::uint8_t payload[dbc::kSensors.length_bytes] = {};
  CHECK(proto::encode(s, 0, payload) == proto::CodecStatus::kOutOfRange);
  proto::SensorFrame decoded;
  std::uint8_t alive = 0;
  REQUIRE(proto::decode(payload, sizeof payload, decoded, alive) == proto::CodecStatus::kOk);
  CHECK(decoded.pressure_pa[0] == kPressureLimit);

  Rig rig;
  std::uint32_t step = run_good(rig, 0, 1);
  rig.cycle(step++, Sensors::kOutOfRange);
  CHECK(rig.ecu().counters().out_of_range == 1);
  CHECK(rig.ecu().counters().missed_cycles == 1);
  CHECK(rig.ecu().counters().sensor_frames == 1);
  CHECK(rig.ecu().counters().bad_crc == 0);
  CHECK(rig.ecu().counters().bad_counter == 0);
  CycleResult r;
  while (step < kStatusEvery) r = rig.cycle(step++);  // up to the first status frame
  REQUIRE(r.got_status);
  CHECK((r.status.fault_flags & proto::kFaultSensorOutOfRange) != 0);
  CHECK(r.status.rejected_frames == 1);
  CHECK(rig.ecu().mode() == EcuMode::kActive);
}

// Property: with SYNC but no SENSORS each cycle counts as missed; the ECU holds 3 cycles and is
// DEGRADED from the 4th, still commanding.
TEST_CASE("ECU counts cycles without sensor frames and degrades after 4", "[ecu_app]") {
  Rig rig;
  std::uint32_t step = run_good(rig, 0, 1);
  for (std::uint32_t missing = 1; missing <= kHoldCycles + 2; ++missing) {
    const CycleResult r = rig.cycle(step++, Sensors::kMissing);
    CHECK(rig.ecu().counters().missed_cycles == missing);
    CHECK(rig.ecu().mode() == (missing <= kHoldCycles ? EcuMode::kActive : EcuMode::kDegraded));
    CHECK(r.got_command);
  }
  CHECK(rig.ecu().counters().bad_crc == 0);
  CHECK(rig.ecu().counters().bad_counter == 0);
}
