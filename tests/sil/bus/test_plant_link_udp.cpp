// The lockstep plant's side over the udp transport (bus/plant_link.hpp with the udp port and the
// lockstep spin): the drain ends at the command, and what came after it is not left unannounced.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

#include "../../hal/udp_test_ports.hpp"
#include "bus/plant_link.hpp"
#include "hal/linux/realtime.hpp"
#include "hal/linux/udp_can_port.hpp"
#include "protocol/messages.hpp"

using namespace sftc;

namespace {

namespace dbc = protocol::dbc;

constexpr std::uint64_t kWait_ns = 50000000;  // the period's wait: long beside loopback delivery

template <class Frame>
hal::CanFrame frame_of(const protocol::FrameDescriptor& spec, const Frame& payload,
                       std::uint8_t alive) {
  hal::CanFrame f;
  f.id = spec.can_id;
  f.fd = spec.is_fd;
  f.brs = spec.is_fd;
  f.len = spec.length_bytes;
  REQUIRE(protocol::encode(payload, alive, f.data.data(), f.data.size()) ==
          protocol::CodecStatus::kOk);
  return f;
}

hal::UdpCanPort::Config config_at(std::uint16_t base) {
  hal::UdpCanPort::Config c;
  c.base_port = base;
  return c;
}

}  // namespace

// Property: a frame the ECU sent after its command (here ECU_STATUS, out of the real ECU's
// order) stays in the plant port's batch when the drain stops at the command, and the next
// period's wait returns at once for it: it is taken (ρ̂ applied) even in a period with no
// answer, instead of the wait blocking to its deadline with the frame unseen.
TEST_CASE("PlantLink over udp takes a frame that followed the command in the next period",
          "[bus]") {
  const std::uint16_t base = hal::test::free_udp_base_port();
  REQUIRE(base != 0);
  hal::UdpCanPort plant_port, ecu_port;
  std::string error;
  REQUIRE(plant_port.open(config_at(base), error) == hal::ErrorCode::kOk);
  REQUIRE(ecu_port.open(config_at(base), error) == hal::ErrorCode::kOk);
  protocol::EcuStatusFrame status;
  status.mode = protocol::EcuMode::kActive;
  status.effectiveness = {1.0F, 0.25F, 1.0F, 1.0F};
  const protocol::ValveCommandFrame command{{0.001F, 0.0F, 0.0F, 0.0F}, {}};
  int period = 0;
  int answered = 0;
  const auto wait = [&] {
    hal::CanFrame f;
    while (period == 0 && ecu_port.receive(f) == hal::ErrorCode::kOk) {
      if (f.id != dbc::kSync.can_id) continue;
      const hal::CanFrame answer[] = {frame_of(dbc::kValveCommand, command, 0),
                                      frame_of(dbc::kEcuStatus, status, 0)};
      REQUIRE(ecu_port.send_all(answer, 2) == hal::ErrorCode::kOk);
      ++answered;
    }
    return hal::rt::wait_receivable_spin_until_ns(plant_port, hal::rt::monotonic_ns() + kWait_ns);
  };
  sil::PlantLink link(plant_port, wait);
  const plant::Outputs y = plant::Outputs::Zero();

  sil::ControlSample out;
  link(y, 0, out);  // period 0: command, then the status behind it
  CHECK(answered == 1);
  CHECK(link.counters().commands == 1);
  CHECK(out.rho_hat[1] == 1.0);  // the drain stopped at the command
  period = 1;                    // period 1: the ECU is silent
  link(y, 1000, out);
  CHECK(link.counters().missing_commands == 1);
  CHECK(link.counters().status_frames == 1);
  CHECK(out.rho_hat[1] == Approx(0.25).margin(0.01));
  CHECK_FALSE(plant_port.holds_received());
}
