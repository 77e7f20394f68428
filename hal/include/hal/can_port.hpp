#pragma once
// The CAN port the firmware app sees. Both calls are non-blocking so the app's fixed-rate loop owns
// all waiting (the tick on a target; a host waits on hal/linux's PollableCanPort); no exceptions,
// no heap.
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/error_code.hpp"

namespace sftc::hal {

/// ISO 11898 fault confinement as Zephyr's can_state / SocketCAN's error frames report it.
enum class BusState : std::uint8_t { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };

constexpr const char* to_string(BusState state) {
  switch (state) {
    case BusState::kErrorActive:
      return "ERROR_ACTIVE";
    case BusState::kErrorWarning:
      return "ERROR_WARNING";
    case BusState::kErrorPassive:
      return "ERROR_PASSIVE";
    case BusState::kBusOff:
      return "BUS_OFF";
  }
  return "unknown";
}

struct CanCounters {
  std::uint64_t tx = 0;          ///< frames handed to the bus
  std::uint64_t rx = 0;          ///< frames delivered to the app
  std::uint64_t tx_dropped = 0;  ///< sends refused for a full queue (kWouldBlock)
  std::uint64_t rx_dropped = 0;  ///< frames lost before the app read them (queue overflow)
  std::uint64_t errors = 0;      ///< error frames and malformed input seen by the port
};

class CanPort {
 public:
  virtual ~CanPort() = default;
  /// Queues one frame; kWouldBlock (counted in tx_dropped) when the queue is full, kBusOff when
  /// the controller is bus-off, kInvalidFrame when frame_is_valid() fails.
  virtual ErrorCode send(const CanFrame& frame) = 0;
  /// Queues frames in order, as send() each would; a port may hand them over in one go (the
  /// loopback transport: one system call). Returns the first error, after trying every frame.
  virtual ErrorCode send_all(const CanFrame* frames, std::size_t count) {
    ErrorCode first = ErrorCode::kOk;
    for (std::size_t i = 0; i < count; ++i) {
      const ErrorCode e = send(frames[i]);
      if (first == ErrorCode::kOk) first = e;
    }
    return first;
  }
  /// Takes the oldest received frame; kEmpty when none is queued.
  virtual ErrorCode receive(CanFrame& frame) = 0;
  virtual BusState state() const = 0;
  virtual const CanCounters& counters() const = 0;
};

}  // namespace sftc::hal
