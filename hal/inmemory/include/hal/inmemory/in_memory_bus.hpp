#pragma once
// A CAN bus inside one process, for unit tests and `--bus inproc` (plant and firmware stepped in
// one thread). SocketCAN semantics: a sent frame reaches every other endpoint; the sender only if
// it asked for its own messages (CAN_RAW_RECV_OWN_MSGS). Fixed capacity, no heap, single-threaded
// by design: lockstep runs are deterministic only if delivery order is.
#include <array>
#include <cstddef>

#include "hal/can_port.hpp"
#include "hal/inmemory/frame_ring.hpp"
#include "hal/monotonic_clock.hpp"

namespace sftc::hal {

class InMemoryBus {
 public:
  static constexpr std::size_t kMaxEndpoints = 8;
  static constexpr std::size_t kRxQueueDepth = 64;

  /// Frames are stamped with clock.now_us() when sent (an ideal bus: zero latency).
  explicit InMemoryBus(const MonotonicClock& clock) : clock_(clock) {}
  InMemoryBus(const InMemoryBus&) = delete;
  InMemoryBus& operator=(const InMemoryBus&) = delete;

  /// A new endpoint, owned by the bus; nullptr when all kMaxEndpoints are taken.
  CanPort* attach(bool receive_own_messages);

  /// Fault injection: every endpoint reports this state; sends fail with kBusOff while bus-off.
  void set_bus_state(BusState state) { state_ = state; }

 private:
  class Endpoint final : public CanPort {
   public:
    ErrorCode send(const CanFrame& frame) override;
    ErrorCode receive(CanFrame& frame) override;
    BusState state() const override { return bus_->state_; }
    const CanCounters& counters() const override { return counters_; }

   private:
    friend class InMemoryBus;
    void enqueue(const CanFrame& frame);

    InMemoryBus* bus_ = nullptr;
    bool receive_own_ = false;
    FrameRing<kRxQueueDepth> rx_;
    CanCounters counters_;
  };

  void deliver(const Endpoint& sender, const CanFrame& frame);

  const MonotonicClock& clock_;
  BusState state_ = BusState::kErrorActive;
  std::array<Endpoint, kMaxEndpoints> endpoints_{};
  std::size_t attached_ = 0;
};

}  // namespace sftc::hal
