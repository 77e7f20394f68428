#pragma once
// The ECU application: the firmware core behind the HAL. Frames in (SENSORS, SYNC), E2E and range
// checks, the link supervisor, one Controller::step per cycle, frames out (VALVE_CMD every cycle,
// ECU_STATUS every status period). Portable: no heap, no exceptions, no clock of its own (time and
// the port are passed in), so the same loop runs on Linux and on the MCU.
#include <cstdint>

#include "app/link_supervisor.hpp"
#include "control/controller.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"

namespace sftc::app {

/// Rejected frames by reason, and what the ECU did.
struct EcuCounters {
  std::uint32_t sensor_frames = 0;  ///< accepted SENSORS frames
  std::uint32_t bad_crc = 0;        ///< CRC or length wrong
  std::uint32_t bad_counter = 0;    ///< alive counter repeated or jumped
  std::uint32_t out_of_range = 0;   ///< a value outside its DBC range
  std::uint32_t missed_cycles = 0;  ///< cycles without a fresh SENSORS frame
  std::uint32_t commands_sent = 0;
  std::uint32_t send_failures = 0;  ///< the port refused a frame
};

class EcuApp {
 public:
  EcuApp(const fw::ControllerParams& controller, const app::SupervisorConfig& supervisor);

  /// Feed one received frame. Returns true when it is a good SYNC frame; `step` is then its step.
  bool on_frame(const hal::CanFrame& frame, std::uint32_t& step);
  /// One control cycle for `step` at `now_us`: sends VALVE_CMD (alive counter = step mod 16).
  void run_cycle(std::uint32_t step, std::uint64_t now_us, hal::CanPort& port);

  protocol::EcuMode mode() const { return supervisor_.mode(); }
  const EcuCounters& counters() const { return counters_; }

 private:
  void on_sensors(const hal::CanFrame& frame);
  void send_status(hal::CanPort& port);

  fw::Controller controller_;
  app::LinkSupervisor<1> supervisor_;
  protocol::E2eChecker sensor_check_;
  protocol::E2eChecker sync_check_;
  AgedValue<fw::SensorSample> sensors_;  ///< the last good SENSORS frame and its age
  std::uint16_t fault_bits_ = 0;         ///< kFault* seen since the last status frame
  std::uint8_t status_alive_ = 0;
  std::uint32_t status_every_ = 10;  ///< control cycles per ECU_STATUS frame
  std::uint32_t cycles_ = 0;
  EcuCounters counters_{};
};

}  // namespace sftc::app
