#pragma once
// The frames of sil/protocol/suspension.dbc in SI units, and their codec. encode() fills a whole
// payload (unused bits 0, alive counter, CRC); decode() checks length and CRC, then converts.
// Corner order everywhere: FR, FL, RR, RL (as the firmware core's Vec4).
#include <array>
#include <cstddef>
#include <cstdint>

#include "protocol/ecu_mode.hpp"
#include "protocol/suspension_dbc.hpp"
#include "vehicle/vehicle_params.hpp"

namespace sftc::protocol {

enum class CodecStatus : std::uint8_t {
  kOk,
  kBadLength,   ///< decode: size differs from the DBC length; encode: buffer too small
  kBadCrc,      ///< decode: CRC over data ID + payload does not match byte 0
  kOutOfRange,  ///< a value outside its signal's [min, max] (encode: sent clamped; decode: the
                ///< raw field holds a value outside the valid range)
};

using ::sftc::kCorners;  // the one corner count (vehicle/vehicle_params.hpp)

/// STS_FaultFlags bits (DBC comment). Bits 0..2 are the control core's StatusFlag values (the app
/// static_asserts it, app/ecu_app.cpp).
constexpr std::uint16_t kFaultInputRejected = 1U << 0U;
constexpr std::uint16_t kFaultSpoolSaturated = 1U << 1U;
constexpr std::uint16_t kFaultCornerWeak = 1U << 2U;
constexpr std::uint16_t kFaultSensorTimeout = 1U << 3U;
constexpr std::uint16_t kFaultSensorBadCrc = 1U << 4U;
constexpr std::uint16_t kFaultSensorCounter = 1U << 5U;
constexpr std::uint16_t kFaultSensorOutOfRange = 1U << 6U;
constexpr std::uint16_t kFaultSyncLost = 1U << 7U;

struct SyncFrame {
  std::uint32_t step = 0;  ///< control period index since start (wraps at 2^32)
};

/// The ten measured outputs y.
struct SensorFrame {
  std::array<float, kCorners> pressure_pa{};  ///< actuator load pressures [Pa]
  float heave_m = 0.0F;                       ///< z [m]
  float pitch_rad = 0.0F;                     ///< θ [rad]
  float roll_rad = 0.0F;                      ///< φ [rad]
  float heave_rate_mps = 0.0F;                ///< ż [m/s]
  float pitch_rate_radps = 0.0F;              ///< θ̇ [rad/s]
  float roll_rate_radps = 0.0F;               ///< φ̇ [rad/s]
};

struct ValveCommandFrame {
  std::array<float, kCorners> spool_cmd_m{};  ///< spool position commands [m]
  std::array<bool, kCorners> bypass_open{};   ///< bypass valve across the piston: true = open
};

struct EcuStatusFrame {
  EcuMode mode = EcuMode::kInit;
  std::uint16_t fault_flags = 0;                ///< kFault* bits
  std::array<float, kCorners> effectiveness{};  ///< ρ̂ per corner [-], 0..1
  std::uint16_t rejected_frames = 0;            ///< received frames rejected since start
};

/// Fills payload[0 .. length_bytes) of the frame: values, alive counter (low 4 bits of `alive`),
/// CRC. kBadLength (nothing written) if `size_bytes` is smaller than the frame; a larger buffer
/// (e.g. hal::CanFrame::data) is fine, the bytes past the frame are left alone.
CodecStatus encode(const SyncFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes);
CodecStatus encode(const SensorFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes);
CodecStatus encode(const ValveCommandFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes);
CodecStatus encode(const EcuStatusFrame& frame, std::uint8_t alive, std::uint8_t* payload,
                   std::size_t size_bytes);

// The same with the payload length in the type, so a wrong buffer does not compile.
// NOLINTBEGIN(cppcoreguidelines-avoid-c-arrays): the length-typed interface is the point here.
inline CodecStatus encode(const SyncFrame& frame, std::uint8_t alive,
                          std::uint8_t (&payload)[dbc::kSync.length_bytes]) {
  return encode(frame, alive, payload, sizeof payload);
}
inline CodecStatus encode(const SensorFrame& frame, std::uint8_t alive,
                          std::uint8_t (&payload)[dbc::kSensors.length_bytes]) {
  return encode(frame, alive, payload, sizeof payload);
}
inline CodecStatus encode(const ValveCommandFrame& frame, std::uint8_t alive,
                          std::uint8_t (&payload)[dbc::kValveCommand.length_bytes]) {
  return encode(frame, alive, payload, sizeof payload);
}
inline CodecStatus encode(const EcuStatusFrame& frame, std::uint8_t alive,
                          std::uint8_t (&payload)[dbc::kEcuStatus.length_bytes]) {
  return encode(frame, alive, payload, sizeof payload);
}
// NOLINTEND(cppcoreguidelines-avoid-c-arrays)

/// `frame` and `alive` are written whenever length and CRC are good (also on kOutOfRange, with
/// the decoded, unclamped values); on kBadLength / kBadCrc they are left untouched.
CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, SyncFrame& frame,
                   std::uint8_t& alive);
CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, SensorFrame& frame,
                   std::uint8_t& alive);
CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, ValveCommandFrame& frame,
                   std::uint8_t& alive);
CodecStatus decode(const std::uint8_t* payload, std::size_t size_bytes, EcuStatusFrame& frame,
                   std::uint8_t& alive);

}  // namespace sftc::protocol
