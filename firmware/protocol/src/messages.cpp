#include "protocol/messages.hpp"

#include "protocol/e2e.hpp"

namespace sftc::protocol {
namespace {

constexpr bool names_equal(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

constexpr bool signal_is(const FrameDescriptor& frame, std::size_t index, const char* name) {
  return index < frame.signal_count && names_equal(frame.signals[index].name, name);
}

// The named indices below must point at the signals they name.
static_assert(signal_is(dbc::kSync, dbc::sync_signal::kStepCounter, "SYNC_StepCounter"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kPressureFr, "SNS_PressureFr"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kPressureFr + 3U, "SNS_PressureRl"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kHeave, "SNS_Heave"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kPitch, "SNS_Pitch"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kRoll, "SNS_Roll"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kHeaveRate, "SNS_HeaveRate"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kPitchRate, "SNS_PitchRate"));
static_assert(signal_is(dbc::kSensors, dbc::sensor_signal::kRollRate, "SNS_RollRate"));
static_assert(signal_is(dbc::kValveCommand, dbc::command_signal::kSpoolFr, "CMD_SpoolFr"));
static_assert(signal_is(dbc::kValveCommand, dbc::command_signal::kSpoolFr + 3U, "CMD_SpoolRl"));
static_assert(signal_is(dbc::kValveCommand, dbc::command_signal::kBypassFr, "CMD_BypassFr"));
static_assert(signal_is(dbc::kValveCommand, dbc::command_signal::kBypassFr + 3U, "CMD_BypassRl"));
static_assert(signal_is(dbc::kEcuStatus, dbc::status_signal::kMode, "STS_Mode"));
static_assert(signal_is(dbc::kEcuStatus, dbc::status_signal::kFaultFlags, "STS_FaultFlags"));
static_assert(signal_is(dbc::kEcuStatus, dbc::status_signal::kEffectivenessFr,
                        "STS_EffectivenessFr"));
static_assert(signal_is(dbc::kEcuStatus, dbc::status_signal::kEffectivenessFr + 3U,
                        "STS_EffectivenessRl"));
static_assert(signal_is(dbc::kEcuStatus, dbc::status_signal::kRejectedFrames,
                        "STS_RejectedFrames"));
static_assert(dbc::kSensors.length_bytes == 24U && dbc::kEcuStatus.length_bytes == 12U);

/// Writes one payload: a running status collects out-of-range values of the signals written.
class Writer {
 public:
  Writer(const FrameDescriptor& frame, std::uint8_t* payload) : frame_(frame), payload_(payload) {
    for (std::size_t i = 0; i < frame_.length_bytes; ++i) payload_[i] = 0U;
  }

  void physical(std::size_t index, float value) {
    bool in_range = true;
    const std::int64_t raw = to_raw(frame_.signals[index], value, in_range);
    in_range_ = in_range_ && in_range;
    write_raw(frame_.signals[index], raw, payload_, frame_.length_bytes);
  }

  void integer(std::size_t index, std::int64_t raw) {
    const SignalDescriptor& signal = frame_.signals[index];
    const std::int64_t lowest = raw_min(signal);
    const std::int64_t highest = raw_max(signal);
    in_range_ = in_range_ && raw >= lowest && raw <= highest;
    const std::int64_t clamped = raw < lowest ? lowest : (raw > highest ? highest : raw);
    write_raw(signal, clamped, payload_, frame_.length_bytes);
  }

  CodecStatus finish(std::uint8_t alive) {
    e2e_protect(frame_.data_id, alive, payload_, frame_.length_bytes);
    return in_range_ ? CodecStatus::kOk : CodecStatus::kOutOfRange;
  }

 private:
  const FrameDescriptor& frame_;
  std::uint8_t* payload_;
  bool in_range_ = true;
};

/// Reads one checked payload; a running status collects out-of-range raw values.
class Reader {
 public:
  Reader(const FrameDescriptor& frame, const std::uint8_t* payload)
      : frame_(frame), payload_(payload) {}

  float physical(std::size_t index) {
    bool in_range = true;
    const SignalDescriptor& signal = frame_.signals[index];
    const float value =
        to_physical(signal, read_raw(signal, payload_, frame_.length_bytes), in_range);
    in_range_ = in_range_ && in_range;
    return value;
  }

  std::int64_t integer(std::size_t index) {
    const SignalDescriptor& signal = frame_.signals[index];
    const std::int64_t raw = read_raw(signal, payload_, frame_.length_bytes);
    in_range_ = in_range_ && raw >= raw_min(signal) && raw <= raw_max(signal);
    return raw;
  }

  std::uint8_t alive() const { return e2e_alive_counter(payload_, frame_.length_bytes); }
  CodecStatus status() const { return in_range_ ? CodecStatus::kOk : CodecStatus::kOutOfRange; }

 private:
  const FrameDescriptor& frame_;
  const std::uint8_t* payload_;
  bool in_range_ = true;
};

bool fits(const FrameDescriptor& frame, const std::uint8_t* payload, std::size_t size_bytes) {
  return payload != nullptr && size_bytes >= frame.length_bytes;
}

CodecStatus check(const FrameDescriptor& frame, const std::uint8_t* payload,
                  std::size_t size_bytes) {
  if (payload == nullptr || size_bytes != frame.length_bytes) return CodecStatus::kBadLength;
  if (!e2e_crc_matches(frame.data_id, payload, size_bytes)) return CodecStatus::kBadCrc;
  return CodecStatus::kOk;
}

}  // namespace

CodecStatus encode(const SyncFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes) {
  if (!fits(dbc::kSync, payload, size_bytes)) return CodecStatus::kBadLength;
  Writer writer(dbc::kSync, payload);
  writer.integer(dbc::sync_signal::kStepCounter, frame.step);
  return writer.finish(alive);
}

CodecStatus encode(const SensorFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes) {
  if (!fits(dbc::kSensors, payload, size_bytes)) return CodecStatus::kBadLength;
  Writer writer(dbc::kSensors, payload);
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    writer.physical(dbc::sensor_signal::kPressureFr + corner, frame.pressure_pa[corner]);
  }
  writer.physical(dbc::sensor_signal::kHeave, frame.heave_m);
  writer.physical(dbc::sensor_signal::kPitch, frame.pitch_rad);
  writer.physical(dbc::sensor_signal::kRoll, frame.roll_rad);
  writer.physical(dbc::sensor_signal::kHeaveRate, frame.heave_rate_mps);
  writer.physical(dbc::sensor_signal::kPitchRate, frame.pitch_rate_radps);
  writer.physical(dbc::sensor_signal::kRollRate, frame.roll_rate_radps);
  return writer.finish(alive);
}

CodecStatus encode(const ValveCommandFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes) {
  if (!fits(dbc::kValveCommand, payload, size_bytes)) return CodecStatus::kBadLength;
  Writer writer(dbc::kValveCommand, payload);
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    writer.physical(dbc::command_signal::kSpoolFr + corner, frame.spool_cmd_m[corner]);
  }
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    writer.integer(dbc::command_signal::kBypassFr + corner, frame.bypass_open[corner] ? 1 : 0);
  }
  return writer.finish(alive);
}

CodecStatus encode(const EcuStatusFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes) {
  if (!fits(dbc::kEcuStatus, payload, size_bytes)) return CodecStatus::kBadLength;
  Writer writer(dbc::kEcuStatus, payload);
  writer.integer(dbc::status_signal::kMode, static_cast<std::int64_t>(frame.mode));
  writer.integer(dbc::status_signal::kFaultFlags, frame.fault_flags);
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    writer.physical(dbc::status_signal::kEffectivenessFr + corner, frame.effectiveness[corner]);
  }
  writer.integer(dbc::status_signal::kRejectedFrames, frame.rejected_frames);
  return writer.finish(alive);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, SyncFrame& frame,
                   std::uint8_t& alive) {
  const CodecStatus status = check(dbc::kSync, payload, size_bytes);
  if (status != CodecStatus::kOk) return status;
  Reader reader(dbc::kSync, payload);
  frame.step = static_cast<std::uint32_t>(reader.integer(dbc::sync_signal::kStepCounter));
  alive = reader.alive();
  return reader.status();
}

CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, SensorFrame& frame,
                   std::uint8_t& alive) {
  const CodecStatus status = check(dbc::kSensors, payload, size_bytes);
  if (status != CodecStatus::kOk) return status;
  Reader reader(dbc::kSensors, payload);
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    frame.pressure_pa[corner] = reader.physical(dbc::sensor_signal::kPressureFr + corner);
  }
  frame.heave_m = reader.physical(dbc::sensor_signal::kHeave);
  frame.pitch_rad = reader.physical(dbc::sensor_signal::kPitch);
  frame.roll_rad = reader.physical(dbc::sensor_signal::kRoll);
  frame.heave_rate_mps = reader.physical(dbc::sensor_signal::kHeaveRate);
  frame.pitch_rate_radps = reader.physical(dbc::sensor_signal::kPitchRate);
  frame.roll_rate_radps = reader.physical(dbc::sensor_signal::kRollRate);
  alive = reader.alive();
  return reader.status();
}

CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, ValveCommandFrame& frame,
                   std::uint8_t& alive) {
  const CodecStatus status = check(dbc::kValveCommand, payload, size_bytes);
  if (status != CodecStatus::kOk) return status;
  Reader reader(dbc::kValveCommand, payload);
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    frame.spool_cmd_m[corner] = reader.physical(dbc::command_signal::kSpoolFr + corner);
  }
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    frame.bypass_open[corner] = reader.integer(dbc::command_signal::kBypassFr + corner) != 0;
  }
  alive = reader.alive();
  return reader.status();
}

CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, EcuStatusFrame& frame,
                   std::uint8_t& alive) {
  const CodecStatus status = check(dbc::kEcuStatus, payload, size_bytes);
  if (status != CodecStatus::kOk) return status;
  Reader reader(dbc::kEcuStatus, payload);
  const std::int64_t mode = reader.integer(dbc::status_signal::kMode);
  // An out-of-range mode is reported as kOutOfRange and read as SAFE, the conservative reading.
  frame.mode = mode <= static_cast<std::int64_t>(protocol::EcuMode::kSafe)
                   ? static_cast<protocol::EcuMode>(mode)
                   : protocol::EcuMode::kSafe;
  frame.fault_flags = static_cast<std::uint16_t>(reader.integer(dbc::status_signal::kFaultFlags));
  for (std::size_t corner = 0; corner < kCorners; ++corner) {
    frame.effectiveness[corner] = reader.physical(dbc::status_signal::kEffectivenessFr + corner);
  }
  frame.rejected_frames =
      static_cast<std::uint16_t>(reader.integer(dbc::status_signal::kRejectedFrames));
  alive = reader.alive();
  return reader.status();
}

}  // namespace sftc::protocol
