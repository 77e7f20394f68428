#pragma once
// sil/protocol/suspension.dbc as constexpr tables: one signal table per frame, in DBC order, and
// one frame descriptor per frame. Written by hand; tests/firmware/protocol checks every field
// against the parsed DBC, so an edit to either side that is not made to both fails the build's
// tests.
#include <array>
#include <cstddef>
#include <cstdint>

#include "protocol/signal.hpp"

namespace sftc::protocol {

struct FrameDescriptor {
  const char* name;             ///< DBC message name
  std::uint32_t can_id;         ///< 11-bit identifier
  std::uint8_t length_bytes;    ///< payload length (a CAN FD length)
  std::uint16_t cycle_time_ms;  ///< DBC GenMsgCycleTime [ms]
  std::uint16_t data_id;        ///< DBC E2EDataID, enters the CRC, never sent
  bool is_fd;                   ///< DBC VFrameFormat StandardCAN_FD
  const SignalDescriptor* signals;
  std::size_t signal_count;
};

namespace dbc {

constexpr ByteOrder kLe = ByteOrder::kLittleEndian;

// Resolutions (= scale): pressure 640 Pa; heave 4 µm; pitch/roll 4 µrad; heave rate 6.25 µm/s;
// pitch/roll rate 6.25 µrad/s; spool 5 µm; ρ̂ 0.001. Ranges leave headroom in the raw field so a
// value outside [min, max] is detectable on decode.
inline constexpr std::array<SignalDescriptor, 3> kSyncSignals{{
    {"SYNC_Crc", 0, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, ""},
    {"SYNC_AliveCounter", 8, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, ""},
    {"SYNC_StepCounter", 16, 32, kLe, false, 1.0, 0.0, 0.0, 4294967295.0, "step"},
}};

inline constexpr std::array<SignalDescriptor, 12> kSensorSignals{{
    {"SNS_Crc", 0, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, ""},
    {"SNS_AliveCounter", 8, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, ""},
    {"SNS_PressureFr", 12, 17, kLe, true, 640.0, 0.0, -40.0e6, 40.0e6, "Pa"},
    {"SNS_PressureFl", 29, 17, kLe, true, 640.0, 0.0, -40.0e6, 40.0e6, "Pa"},
    {"SNS_PressureRr", 46, 17, kLe, true, 640.0, 0.0, -40.0e6, 40.0e6, "Pa"},
    {"SNS_PressureRl", 63, 17, kLe, true, 640.0, 0.0, -40.0e6, 40.0e6, "Pa"},
    {"SNS_Heave", 80, 18, kLe, true, 4.0e-6, 0.0, -0.5, 0.5, "m"},
    {"SNS_Pitch", 98, 18, kLe, true, 4.0e-6, 0.0, -0.5, 0.5, "rad"},
    {"SNS_Roll", 116, 18, kLe, true, 4.0e-6, 0.0, -0.5, 0.5, "rad"},
    {"SNS_HeaveRate", 134, 19, kLe, true, 6.25e-6, 0.0, -1.5, 1.5, "m/s"},
    {"SNS_PitchRate", 153, 19, kLe, true, 6.25e-6, 0.0, -1.5, 1.5, "rad/s"},
    {"SNS_RollRate", 172, 19, kLe, true, 6.25e-6, 0.0, -1.5, 1.5, "rad/s"},
}};

inline constexpr std::array<SignalDescriptor, 10> kValveCommandSignals{{
    {"CMD_Crc", 0, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, ""},
    {"CMD_AliveCounter", 8, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, ""},
    {"CMD_SpoolFr", 12, 13, kLe, true, 5.0e-6, 0.0, -0.02, 0.02, "m"},
    {"CMD_SpoolFl", 25, 13, kLe, true, 5.0e-6, 0.0, -0.02, 0.02, "m"},
    {"CMD_SpoolRr", 38, 13, kLe, true, 5.0e-6, 0.0, -0.02, 0.02, "m"},
    {"CMD_SpoolRl", 51, 13, kLe, true, 5.0e-6, 0.0, -0.02, 0.02, "m"},
    {"CMD_BypassFr", 64, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"CMD_BypassFl", 65, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"CMD_BypassRr", 66, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, ""},
    {"CMD_BypassRl", 67, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, ""},
}};

inline constexpr std::array<SignalDescriptor, 9> kEcuStatusSignals{{
    {"STS_Crc", 0, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, ""},
    {"STS_AliveCounter", 8, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, ""},
    {"STS_Mode", 12, 4, kLe, false, 1.0, 0.0, 0.0, 3.0, ""},
    {"STS_FaultFlags", 16, 16, kLe, false, 1.0, 0.0, 0.0, 65535.0, ""},
    {"STS_EffectivenessFr", 32, 10, kLe, false, 0.001, 0.0, 0.0, 1.0, ""},
    {"STS_EffectivenessFl", 42, 10, kLe, false, 0.001, 0.0, 0.0, 1.0, ""},
    {"STS_EffectivenessRr", 52, 10, kLe, false, 0.001, 0.0, 0.0, 1.0, ""},
    {"STS_EffectivenessRl", 62, 10, kLe, false, 0.001, 0.0, 0.0, 1.0, ""},
    {"STS_RejectedFrames", 72, 16, kLe, false, 1.0, 0.0, 0.0, 65535.0, "frames"},
}};

inline constexpr FrameDescriptor kSync{
    "SYNC", 0x040U, 6U, 1U, 0x1040U, true, kSyncSignals.data(), kSyncSignals.size()};
inline constexpr FrameDescriptor kSensors{
    "SENSORS", 0x100U, 24U, 1U, 0x1100U, true, kSensorSignals.data(), kSensorSignals.size()};
inline constexpr FrameDescriptor kValveCommand{"VALVE_CMD",
                                               0x110U,
                                               12U,
                                               1U,
                                               0x1110U,
                                               true,
                                               kValveCommandSignals.data(),
                                               kValveCommandSignals.size()};
inline constexpr FrameDescriptor kEcuStatus{"ECU_STATUS",
                                            0x300U,
                                            12U,
                                            10U,
                                            0x1300U,
                                            true,
                                            kEcuStatusSignals.data(),
                                            kEcuStatusSignals.size()};

inline constexpr std::array<FrameDescriptor, 4> kFrames{
    {kSync, kSensors, kValveCommand, kEcuStatus}};

/// Positions of the signals in their tables (checked against the names in messages.cpp).
namespace sync_signal {
constexpr std::size_t kStepCounter = 2;
}
namespace sensor_signal {
constexpr std::size_t kPressureFr = 2;  ///< then Fl, Rr, Rl
constexpr std::size_t kHeave = 6;
constexpr std::size_t kPitch = 7;
constexpr std::size_t kRoll = 8;
constexpr std::size_t kHeaveRate = 9;
constexpr std::size_t kPitchRate = 10;
constexpr std::size_t kRollRate = 11;
}  // namespace sensor_signal
namespace command_signal {
constexpr std::size_t kSpoolFr = 2;   ///< then Fl, Rr, Rl
constexpr std::size_t kBypassFr = 6;  ///< then Fl, Rr, Rl
}  // namespace command_signal
namespace status_signal {
constexpr std::size_t kMode = 2;
constexpr std::size_t kFaultFlags = 3;
constexpr std::size_t kEffectivenessFr = 4;  ///< then Fl, Rr, Rl
constexpr std::size_t kRejectedFrames = 8;
}  // namespace status_signal

}  // namespace dbc
}  // namespace sftc::protocol
