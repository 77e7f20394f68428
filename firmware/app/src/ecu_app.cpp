#include "app/ecu_app.hpp"

#include "app/frame_builder.hpp"

namespace sftc::app {
namespace {

using protocol::CodecStatus;
using protocol::E2eStatus;

// ECU_STATUS carries the control core's status flags in its low bits, unchanged.
static_assert(protocol::kFaultInputRejected == fw::kInputRejected);
static_assert(protocol::kFaultSpoolSaturated == fw::kSpoolSaturated);
static_assert(protocol::kFaultCornerWeak == fw::kCornerWeak);

protocol::E2eConfig e2e_config(const protocol::FrameDescriptor& d) {
  // One lost frame is tolerated by the counter check; the supervisor handles longer gaps.
  return {d.data_id, d.length_bytes, 2};
}

/// Control cycles per ECU_STATUS frame: the status cycle time is in ms, the control period may be
/// 1 ms or 0.1 ms. Both are positive, so + 0.5 and truncation round to nearest without libm on the
/// MCU.
std::uint32_t cycles_per_status(fw::Real period_s) {
  const auto cycles =
      static_cast<float>(protocol::dbc::kEcuStatus.cycle_time_ms) * 1e-3F / period_s;
  return static_cast<std::uint32_t>(cycles + 0.5F);  // NOLINT(bugprone-incorrect-roundings)
}

fw::SensorSample to_sample(const protocol::SensorFrame& s) {
  fw::SensorSample y;
  for (std::size_t i = 0; i < protocol::kCorners; ++i) {
    y.pressure_pa[static_cast<Eigen::Index>(i)] = s.pressure_pa[i];
  }
  y.pose = fw::Vec3(s.heave_m, s.pitch_rad, s.roll_rad);
  y.rate = fw::Vec3(s.heave_rate_mps, s.pitch_rate_radps, s.roll_rate_radps);
  return y;
}

}  // namespace

EcuApp::EcuApp(const fw::ControllerParams& controller, const app::SupervisorConfig& supervisor)
    : controller_(controller),
      supervisor_(supervisor),
      sensor_check_(e2e_config(protocol::dbc::kSensors)),
      sync_check_(e2e_config(protocol::dbc::kSync)),
      status_every_(cycles_per_status(controller.period_s)) {}

void EcuApp::on_sensors(const hal::CanFrame& frame) {
  const E2eStatus e2e = sensor_check_.check(frame.data.data(), frame.len);
  if (e2e == E2eStatus::kBadCrc || e2e == E2eStatus::kBadLength) {
    ++counters_.bad_crc;
    fault_bits_ |= protocol::kFaultSensorBadCrc;
    return;
  }
  if (!protocol::e2e_accepted(e2e)) {
    ++counters_.bad_counter;
    fault_bits_ |= protocol::kFaultSensorCounter;
    return;
  }
  protocol::SensorFrame decoded;
  std::uint8_t alive = 0;
  if (protocol::decode(frame.data.data(), frame.len, decoded, alive) != CodecStatus::kOk) {
    ++counters_.out_of_range;
    fault_bits_ |= protocol::kFaultSensorOutOfRange;
    return;
  }
  sensors_.write(to_sample(decoded));
  ++counters_.sensor_frames;
}

bool EcuApp::on_frame(const hal::CanFrame& frame, std::uint32_t& step) {
  if (frame.id == protocol::dbc::kSensors.can_id) {
    on_sensors(frame);
    return false;
  }
  if (frame.id != protocol::dbc::kSync.can_id) return false;
  if (!protocol::e2e_accepted(sync_check_.check(frame.data.data(), frame.len))) {
    fault_bits_ |= protocol::kFaultSyncLost;
    return false;
  }
  protocol::SyncFrame sync;
  std::uint8_t alive = 0;
  if (protocol::decode(frame.data.data(), frame.len, sync, alive) != CodecStatus::kOk) return false;
  step = sync.step;
  return true;
}

void EcuApp::run_cycle(std::uint32_t step, std::uint64_t now_us, hal::CanPort& port) {
  const bool fresh = sensors_.fresh();
  if (!fresh) {
    ++counters_.missed_cycles;
    fault_bits_ |= protocol::kFaultSensorTimeout;
  }
  supervisor_.update({fresh});
  // After an outage the counter history is stale: the first intact frame starts it afresh.
  if (supervisor_.freshness(0) == Freshness::kExpired) sensor_check_.reset();

  protocol::ValveCommandFrame command;
  // ACTIVE runs on a fresh or held sample, DEGRADED on the held one until SAFE: never older.
  const fw::SensorSample* sample = sensors_.no_older_than(supervisor_.usable_age_cycles());
  if (supervisor_.control_allowed() && sample != nullptr) {
    const fw::ControlOutput& out =
        controller_.step(*sample, now_us, supervisor_.adaptation_allowed());
    for (std::size_t i = 0; i < protocol::kCorners; ++i) {
      command.spool_cmd_m[i] = out.spool_cmd_m[static_cast<Eigen::Index>(i)];
    }
    command.bypass_open = out.bypass_open;  // the corners the controller declared dead
  } else {
    controller_.reset();  // INIT or SAFE: spools closed, loops restart clean on recovery
    // SAFE fails to passive: every bypass open, so the struts are springs and dampers, not locked
    // (a car without bypass valves ignores the bits: its struts lock, the paper's passive car).
    if (supervisor_.mode() == protocol::EcuMode::kSafe) command.bypass_open.fill(true);
  }
  // Status before the command: the plant stops waiting at the command, so it then has both on
  // every transport (lockstep determinism).
  ++cycles_;
  if (status_every_ != 0U && cycles_ % status_every_ == 0U) send_status(port);
  sensors_.end_cycle();
  hal::CanFrame frame = frame_for(protocol::dbc::kValveCommand);
  protocol::encode(command, static_cast<std::uint8_t>(step & 0x0FU), frame.data.data(),
                   frame.data.size());
  if (port.send(frame) == hal::ErrorCode::kOk) {
    ++counters_.commands_sent;
  } else {
    ++counters_.send_failures;
  }
}

void EcuApp::send_status(hal::CanPort& port) {
  const fw::ControlOutput& out = controller_.output();
  protocol::EcuStatusFrame status;
  status.mode = supervisor_.mode();
  status.fault_flags = static_cast<std::uint16_t>(fault_bits_ | out.flags);
  for (std::size_t i = 0; i < protocol::kCorners; ++i) {
    status.effectiveness[i] = out.effectiveness[static_cast<Eigen::Index>(i)];
  }
  const std::uint32_t rejected = counters_.bad_crc + counters_.bad_counter + counters_.out_of_range;
  status.rejected_frames = static_cast<std::uint16_t>(rejected > 0xFFFFU ? 0xFFFFU : rejected);
  hal::CanFrame frame = frame_for(protocol::dbc::kEcuStatus);
  protocol::encode(status, status_alive_++, frame.data.data(), frame.data.size());
  if (port.send(frame) != hal::ErrorCode::kOk) ++counters_.send_failures;
  fault_bits_ = 0;
}

}  // namespace sftc::app
