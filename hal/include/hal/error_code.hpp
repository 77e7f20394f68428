#pragma once
// Result of every HAL call: an enum instead of exceptions (the firmware is built without them),
// in the spirit of OpenBSW's ICanTransceiver::ErrorCode.
#include <cstdint>

namespace sftc::hal {

enum class ErrorCode : std::uint8_t {
  kOk,
  kEmpty,            ///< receive: nothing queued (not an error; poll again next cycle)
  kWouldBlock,       ///< send: transmit queue full (ENOBUFS/EAGAIN); frame dropped and counted
  kBusOff,           ///< send: the controller is bus-off; nothing is transmitted until recovery
  kInvalidFrame,     ///< frame violates CAN rules (id range, length, BRS without FD)
  kInvalidArgument,  ///< bad configuration, e.g. a non-loopback address or an unknown interface
  kUnsupported,      ///< the platform lacks the feature (no AF_CAN, interface not FD-capable)
  kNotOpen,          ///< the port was never opened or its open failed
  kIoError,          ///< any other OS error
};

constexpr const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk:
      return "ok";
    case ErrorCode::kEmpty:
      return "empty";
    case ErrorCode::kWouldBlock:
      return "would block";
    case ErrorCode::kBusOff:
      return "bus off";
    case ErrorCode::kInvalidFrame:
      return "invalid frame";
    case ErrorCode::kInvalidArgument:
      return "invalid argument";
    case ErrorCode::kUnsupported:
      return "unsupported";
    case ErrorCode::kNotOpen:
      return "not open";
    case ErrorCode::kIoError:
      return "I/O error";
  }
  return "unknown";
}

}  // namespace sftc::hal
