#include "bus/plant_link.hpp"

#include <limits>
#include <ostream>

#include "app/ecu_app.hpp"
#include "app/frame_builder.hpp"
#include "app/lockstep_ecu.hpp"
#include "canlog/candump_log.hpp"
#include "hal/inmemory/in_memory_bus.hpp"
#include "hal/inmemory/stepped_clock.hpp"
#include "protocol/messages.hpp"

namespace sftc::sil {

using app::frame_for;

protocol::SensorFrame sensor_frame(const plant::Outputs& y) {
  protocol::SensorFrame s;
  for (std::size_t i = 0; i < 4; ++i)
    s.pressure_pa[i] = static_cast<float>(y[static_cast<Eigen::Index>(i)]);
  s.heave_m = static_cast<float>(y[4]);
  s.heave_rate_mps = static_cast<float>(y[5]);
  s.pitch_rad = static_cast<float>(y[6]);
  s.pitch_rate_radps = static_cast<float>(y[7]);
  s.roll_rad = static_cast<float>(y[8]);
  s.roll_rate_radps = static_cast<float>(y[9]);
  return s;
}

PlantLink::PlantLink(hal::CanPort& port, std::function<bool()> wait, std::uint32_t hold_cycles,
                     bool open_bypass_on_timeout)
    : port_(port),
      wait_(std::move(wait)),
      hold_cycles_(hold_cycles),
      open_bypass_on_timeout_(open_bypass_on_timeout) {}

void PlantLink::on_frame(const hal::CanFrame& frame, std::uint8_t expected_alive,
                         bool& got_command) {
  std::uint8_t alive = 0;
  if (frame.id == protocol::dbc::kValveCommand.can_id) {
    protocol::ValveCommandFrame cmd;
    if (protocol::decode(frame.data.data(), frame.len, cmd, alive) != protocol::CodecStatus::kOk) {
      ++counters_.rejected;
      return;
    }
    ++counters_.frames_heard;
    if (alive != expected_alive) return;  // a late command of an earlier cycle
    for (int i = 0; i < 4; ++i)
      command_[i] = static_cast<double>(cmd.spool_cmd_m[static_cast<std::size_t>(i)]);
    bypass_ = cmd.bypass_open;
    got_command = true;
  } else if (frame.id == protocol::dbc::kEcuStatus.can_id) {
    protocol::EcuStatusFrame status;
    if (protocol::decode(frame.data.data(), frame.len, status, alive) ==
        protocol::CodecStatus::kOk) {
      for (int i = 0; i < 4; ++i)
        rho_hat_[i] = static_cast<double>(status.effectiveness[static_cast<std::size_t>(i)]);
      ++counters_.status_frames;
      ++counters_.frames_heard;
    }
  }
}

void PlantLink::operator()(const plant::Outputs& y, std::uint64_t /*t_us*/, ControlSample& out) {
  const auto alive = static_cast<std::uint8_t>(step_ & 0x0FU);
  hal::CanFrame sensors = frame_for(protocol::dbc::kSensors);
  protocol::encode(sensor_frame(y), alive, sensors.data.data(), sensors.data.size());
  hal::CanFrame sync = frame_for(protocol::dbc::kSync);
  protocol::encode(protocol::SyncFrame{step_}, alive, sync.data.data(), sync.data.size());
  const hal::CanFrame frames[] = {sensors, sync};
  port_.send_all(frames, 2);  // one hand-over: the ECU finds both when it wakes

  // Wait first, then drain: the answer cannot be there before the ECU ran, and a drain right
  // after the send would only find the queue empty (one system call a period on a socket).
  // The drain ends at the command, the ECU's last frame of a cycle (status before command,
  // ecu_app.cpp), not at kEmpty: on a socket that kEmpty is one more system call on the loop's
  // critical path. Whatever came after the command is taken next period (the wait returns at
  // once while the port holds frames: PollableCanPort::holds_received).
  bool got_command = false;
  while (wait_()) {
    hal::CanFrame frame;
    while (!got_command && port_.receive(frame) == hal::ErrorCode::kOk) {
      on_frame(frame, alive, got_command);
    }
    if (got_command) break;
  }
  if (got_command) {
    missed_ = 0;
    ++counters_.commands;
  } else {
    ++counters_.missing_commands;
    if (++missed_ > hold_cycles_) {  // held too long: close the spools, open the bypasses
      command_.setZero();
      bypass_.fill(open_bypass_on_timeout_);
    }
  }
  out.spool_cmd_m = command_;
  out.bypass_open = bypass_;
  out.pressure_ref_pa.setConstant(std::numeric_limits<double>::quiet_NaN());  // not on the bus
  out.rho_hat = rho_hat_;
  ++step_;
}

RunResult run_lockstep_in_process(const RunConfig& config, std::ostream* log) {
  hal::SteppedClock clock;
  hal::InMemoryBus bus(clock);
  hal::CanPort& plant_port = *bus.attach(false);
  hal::CanPort& ecu_port = *bus.attach(false);
  hal::CanPort& recorder = *bus.attach(false);
  app::EcuApp ecu(config.controller, app::SupervisorConfig{});
  app::LockstepEcu lockstep(ecu, app::period_us_of(config.controller));

  const auto drain_recorder = [&] {
    hal::CanFrame f;
    while (recorder.receive(f) == hal::ErrorCode::kOk) {
      if (log != nullptr) *log << format_candump_line(f.timestamp_us, "vcan0", f) << '\n';
    }
  };
  // The ECU runs right here when the plant waits: one pass over its queue is one cycle.
  const auto run_ecu = [&]() -> bool {
    drain_recorder();
    const bool ran = lockstep.service(ecu_port) > 0;
    drain_recorder();
    return ran;
  };
  PlantLink link(plant_port, run_ecu, PlantLink::kDefaultHoldCycles,
                 config.scenario.plant.bypass.open_on_timeout);
  RunResult result =
      run_loop(config, [&](const plant::Outputs& y, std::uint64_t t_us, ControlSample& out) {
        clock.set(t_us);
        link(y, t_us, out);
      });
  drain_recorder();
  return result;
}

}  // namespace sftc::sil
