#pragma once
// What the plant side sends the ECU for one golden record: SENSORS (y, alive = step mod 16) and
// SYNC(step). The host generator and the target ECU test build them with this same code, so the
// VALVE_CMD bytes the ECU answers with can be compared byte for byte.
#include <cstdint>

#include "app/ecu_app.hpp"
#include "app/frame_builder.hpp"
#include "app/lockstep_ecu.hpp"
#include "control/controller.hpp"
#include "golden_format.hpp"
#include "golden_sample.hpp"
#include "hal/can_frame.hpp"
#include "protocol/messages.hpp"

namespace sftc::golden {

inline hal::CanFrame sensors_frame(const Record& r, std::uint32_t step) {
  protocol::SensorFrame s;
  for (std::size_t i = 0; i < 4; ++i) s.pressure_pa[i] = r.y[i];
  s.heave_m = r.y[4];
  s.pitch_rad = r.y[5];
  s.roll_rad = r.y[6];
  s.heave_rate_mps = r.y[7];
  s.pitch_rate_radps = r.y[8];
  s.roll_rate_radps = r.y[9];
  hal::CanFrame f = app::frame_for(protocol::dbc::kSensors);
  protocol::encode(s, static_cast<std::uint8_t>(step & 0x0FU), f.data.data(), f.data.size());
  return f;
}

inline hal::CanFrame sync_frame(std::uint32_t step);

/// The ECU app's cycle for one record, fed as the plant would: SENSORS, then SYNC(step), through
/// the app's one lockstep loop.
inline void ecu_cycle(app::LockstepEcu& ecu, const Record& r, std::uint32_t step,
                      hal::CanPort& port) {
  ecu.on_frame(sensors_frame(r, step), port);
  ecu.on_frame(sync_frame(step), port);
}

inline hal::CanFrame sync_frame(std::uint32_t step) {
  hal::CanFrame f = app::frame_for(protocol::dbc::kSync);
  protocol::encode(protocol::SyncFrame{step}, static_cast<std::uint8_t>(step & 0x0FU),
                   f.data.data(), f.data.size());
  return f;
}

}  // namespace sftc::golden
