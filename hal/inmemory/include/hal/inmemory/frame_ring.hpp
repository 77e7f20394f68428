#pragma once
// A fixed-capacity FIFO of frames: the receive queue of an in-memory endpoint. push() refuses
// when full (the caller counts the drop) instead of overwriting, as a CAN controller's RX FIFO.
#include <array>
#include <cstddef>

#include "hal/can_frame.hpp"

namespace sftc::hal {

template <std::size_t Capacity>
class FrameRing {
  static_assert(Capacity > 0, "a ring needs room for one frame");

 public:
  bool push(const CanFrame& frame) {
    if (size_ == Capacity) return false;
    slots_[(head_ + size_) % Capacity] = frame;
    ++size_;
    return true;
  }
  bool pop(CanFrame& frame) {
    if (size_ == 0) return false;
    frame = slots_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return true;
  }
  std::size_t size() const { return size_; }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  std::array<CanFrame, Capacity> slots_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace sftc::hal
