// The plant's lockstep side (bus/plant_link.hpp) when the ECU stops answering: the last command is
// held for hold_cycles missing periods, then the spools close and the bypasses open (or, with the
// fallback set to close, stay closed); late commands are not applied.
#include <catch2/catch.hpp>

#include <cstdint>
#include <functional>

#include "bus/plant_link.hpp"
#include "hal/inmemory/in_memory_bus.hpp"
#include "hal/inmemory/stepped_clock.hpp"
#include "protocol/messages.hpp"

using namespace sftc;

namespace {

namespace dbc = protocol::dbc;

constexpr std::uint32_t kHoldCycles = 3;      // PlantLink default
constexpr std::uint32_t kAnsweredCycles = 5;  // K: the ECU answers steps 0 .. K-1
constexpr std::uint32_t kSilentCycles = 8;
const protocol::ValveCommandFrame kCommand{{0.001F, -0.002F, 0.0005F, 0.003F},
                                           {false, true, false, false}};
const protocol::ValveCommandFrame kLateCommand{{-0.004F, 0.004F, -0.001F, 0.002F}};

hal::CanFrame command_frame(const protocol::ValveCommandFrame& c, std::uint8_t alive) {
  hal::CanFrame f;
  f.id = dbc::kValveCommand.can_id;
  f.fd = dbc::kValveCommand.is_fd;
  f.brs = dbc::kValveCommand.is_fd;
  f.len = dbc::kValveCommand.length_bytes;
  REQUIRE(protocol::encode(c, alive, f.data.data(), f.data.size()) == protocol::CodecStatus::kOk);
  return f;
}

/// The command as it arrives after the codec's 5 µm quantization.
Eigen::Vector4d on_the_bus(const protocol::ValveCommandFrame& c) {
  const hal::CanFrame f = command_frame(c, 0);
  protocol::ValveCommandFrame decoded;
  std::uint8_t alive = 0;
  REQUIRE(protocol::decode(f.data.data(), f.len, decoded, alive) == protocol::CodecStatus::kOk);
  Eigen::Vector4d v;
  for (int i = 0; i < 4; ++i)
    v[i] = static_cast<double>(decoded.spool_cmd_m[static_cast<std::size_t>(i)]);
  return v;
}

/// What the fake ECU does with the SYNC of a step.
enum class Answer { kOnTime, kLate, kNone };

/// A fake ECU on its own endpoint: on each SYNC it answers as `policy(step)` says. One answer per
/// SYNC, so the plant's wait loop ends when nothing new arrived.
class FakeEcu {
 public:
  template <class Policy>
  FakeEcu(hal::CanPort& port, Policy policy) : port_(port), policy_(policy) {}

  bool operator()() {
    bool answered = false;
    hal::CanFrame f;
    while (port_.receive(f) == hal::ErrorCode::kOk) {
      if (f.id != dbc::kSync.can_id) continue;
      protocol::SyncFrame sync;
      std::uint8_t alive = 0;
      REQUIRE(protocol::decode(f.data.data(), f.len, sync, alive) == protocol::CodecStatus::kOk);
      const Answer a = policy_(sync.step);
      if (a == Answer::kOnTime) {
        REQUIRE(port_.send(command_frame(kCommand, alive)) == hal::ErrorCode::kOk);
        answered = true;
      } else if (a == Answer::kLate) {  // the previous cycle's counter
        const auto late = static_cast<std::uint8_t>((alive + 15U) % 16U);
        REQUIRE(port_.send(command_frame(kLateCommand, late)) == hal::ErrorCode::kOk);
        answered = true;
      }
    }
    return answered;
  }

 private:
  hal::CanPort& port_;
  std::function<Answer(std::uint32_t)> policy_;
};

}  // namespace

// Property: the commanded spools and bypasses are applied while the ECU answers, held for exactly
// 3 periods without a command; from the 4th the spools are exactly 0 and every bypass is open
// (the default fallback) or every bypass closed (fallback "close": hold-then-close, the locked
// struts); every silent period counts as missing.
TEST_CASE(
    "PlantLink holds the last command for 3 missing cycles, then closes the spools and "
    "opens the bypasses, or closes them too",
    "[bus][degradation]") {
  const bool open_on_timeout = GENERATE(true, false);
  const plant::BypassState fallback{open_on_timeout, open_on_timeout, open_on_timeout,
                                    open_on_timeout};
  hal::SteppedClock clock;
  hal::InMemoryBus bus(clock);
  hal::CanPort& plant_port = *bus.attach(false);
  hal::CanPort& ecu_port = *bus.attach(false);
  FakeEcu ecu(ecu_port, [](std::uint32_t step) {
    return step < kAnsweredCycles ? Answer::kOnTime : Answer::kNone;
  });
  sil::PlantLink link(
      plant_port, [&ecu] { return ecu(); }, kHoldCycles, open_on_timeout);
  const Eigen::Vector4d commanded = on_the_bus(kCommand);
  const plant::Outputs y = plant::Outputs::Zero();

  for (std::uint32_t step = 0; step < kAnsweredCycles + kSilentCycles; ++step) {
    sil::ControlSample out;
    link(y, std::uint64_t{step} * 1000U, out);
    if (step < kAnsweredCycles + kHoldCycles) {
      CHECK(out.spool_cmd_m == commanded);
      CHECK(out.bypass_open == kCommand.bypass_open);
    } else {
      CHECK(out.spool_cmd_m == Eigen::Vector4d::Zero());
      CHECK(out.bypass_open == fallback);
    }
    const std::uint32_t missing = step < kAnsweredCycles ? 0U : step - kAnsweredCycles + 1U;
    CHECK(link.counters().missing_commands == missing);
  }
  CHECK(link.counters().commands == kAnsweredCycles);
  CHECK(link.counters().rejected == 0);
}

// Property: a VALVE_CMD with the previous cycle's alive counter (a late frame) is not applied: the
// period counts as missing and the last on-time command stays.
TEST_CASE("PlantLink does not apply a command with a wrong alive counter", "[bus][degradation]") {
  constexpr std::uint32_t kLateStep = 3;
  hal::SteppedClock clock;
  hal::InMemoryBus bus(clock);
  hal::CanPort& plant_port = *bus.attach(false);
  hal::CanPort& ecu_port = *bus.attach(false);
  FakeEcu ecu(ecu_port, [](std::uint32_t step) {
    return step == kLateStep ? Answer::kLate : Answer::kOnTime;
  });
  sil::PlantLink link(plant_port, [&ecu] { return ecu(); });
  const Eigen::Vector4d commanded = on_the_bus(kCommand);
  const plant::Outputs y = plant::Outputs::Zero();

  for (std::uint32_t step = 0; step <= kLateStep + 1U; ++step) {
    sil::ControlSample out;
    link(y, std::uint64_t{step} * 1000U, out);
    CHECK(out.spool_cmd_m == commanded);
    CHECK(link.counters().missing_commands == (step >= kLateStep ? 1U : 0U));
  }
  CHECK(link.counters().commands == kLateStep + 1U);
  CHECK(link.counters().rejected == 0);
}
