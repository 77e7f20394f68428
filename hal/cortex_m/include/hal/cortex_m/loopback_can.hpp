#pragma once
// The CAN mock of the qemu images: two CanDriver ends joined by a wire. A frame transmitted on one
// end is received on the other (SocketCAN semantics for two nodes, no own messages); each end has
// a fixed RX FIFO of kFifoDepth frames like a peripheral's, and a full FIFO refuses the transmit.
#include <cstddef>

#include "hal/cortex_m/can_driver.hpp"
#include "hal/inmemory/frame_ring.hpp"

namespace sftc::hal::cortex_m {

class LoopbackCanBus {
 public:
  static constexpr std::size_t kFifoDepth = 4;

  class End final : public CanDriver {
   public:
    ErrorCode start(const CanBitTiming& timing) override;
    ErrorCode transmit(const CanFrame& frame) override;
    ErrorCode receive(CanFrame& frame) override;
    BusState state() const override { return BusState::kErrorActive; }

   private:
    friend class LoopbackCanBus;
    End* peer_ = nullptr;
    bool started_ = false;
    FrameRing<kFifoDepth> fifo_;
  };

  LoopbackCanBus() {
    a_.peer_ = &b_;
    b_.peer_ = &a_;
  }
  LoopbackCanBus(const LoopbackCanBus&) = delete;
  LoopbackCanBus& operator=(const LoopbackCanBus&) = delete;

  End& ecu_end() { return a_; }
  End& peer_end() { return b_; }

 private:
  End a_;
  End b_;
};

}  // namespace sftc::hal::cortex_m
