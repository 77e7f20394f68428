#pragma once
// hal::CanPort over a CanDriver: the same port semantics as the Linux ports (validation, counters,
// receive timestamps on the app's clock), with a fixed software RX queue that the driver's
// receive interrupt fills (on_rx_interrupt) so no frame is lost while the app loop runs.
#include <cstddef>

#include "hal/cortex_m/can_driver.hpp"
#include "hal/inmemory/frame_ring.hpp"
#include "hal/monotonic_clock.hpp"

namespace sftc::hal::cortex_m {

class McuCanPort final : public CanPort {
 public:
  static constexpr std::size_t kRxQueueDepth = 8;

  McuCanPort(CanDriver& driver, const MonotonicClock& clock) : driver_(driver), clock_(clock) {}

  ErrorCode send(const CanFrame& frame) override;
  ErrorCode receive(CanFrame& frame) override;
  BusState state() const override { return driver_.state(); }
  const CanCounters& counters() const override { return counters_; }

  /// Moves every frame the driver holds into the RX queue (call from the CAN RX interrupt).
  void on_rx_interrupt();

  // Never allocated on a heap: a class deallocation function keeps the virtual destructor from
  // referencing the global operator delete (and with it newlib's free).
  static void operator delete(void* /*p*/, std::size_t /*size*/) {}

 private:
  CanDriver& driver_;
  const MonotonicClock& clock_;
  FrameRing<kRxQueueDepth> rx_;
  CanCounters counters_;
};

}  // namespace sftc::hal::cortex_m
