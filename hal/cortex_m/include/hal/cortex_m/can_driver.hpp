#pragma once
// The one thing a port to a real MCU writes: the CAN peripheral driver (bxCAN, FDCAN, MCAN, ...).
// McuCanPort turns it into the hal::CanPort the ECU app uses (validation, counters, timestamps,
// a software RX queue filled from the receive interrupt); LoopbackCanBus is the mock in the
// qemu images. Non-blocking, no heap, no exceptions: a full mailbox is kWouldBlock.
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/error_code.hpp"

namespace sftc::hal::cortex_m {

/// Bit timing of the DBC's bus (CAN FD, 500 kbit/s arbitration, 2 Mbit/s data).
struct CanBitTiming {
  std::uint32_t nominal_bps = 500000;
  std::uint32_t data_bps = 2000000;
  bool fd = true;
};

class CanDriver {
 public:
  /// Configures the peripheral and joins the bus (leaves init mode); kUnsupported when it cannot
  /// do the timing (e.g. FD on a classic-only controller).
  virtual ErrorCode start(const CanBitTiming& timing) = 0;
  /// Puts one (already validated) frame in a free TX mailbox; kWouldBlock when none is free,
  /// kBusOff while bus-off.
  virtual ErrorCode transmit(const CanFrame& frame) = 0;
  /// Takes the oldest frame of the RX FIFO; kEmpty when none. Called from the RX interrupt (or
  /// the loop, when polling).
  virtual ErrorCode receive(CanFrame& frame) = 0;
  /// The error counters' state (TEC/REC per ISO 11898-1).
  virtual BusState state() const = 0;

 protected:
  CanDriver() = default;
  ~CanDriver() = default;  // never deleted through the interface (no heap)
  CanDriver(const CanDriver&) = default;
  CanDriver& operator=(const CanDriver&) = default;
};

}  // namespace sftc::hal::cortex_m
