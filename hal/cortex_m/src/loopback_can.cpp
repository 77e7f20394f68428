#include "hal/cortex_m/loopback_can.hpp"

namespace sftc::hal::cortex_m {

ErrorCode LoopbackCanBus::End::start(const CanBitTiming& timing) {
  if (timing.nominal_bps == 0U || (timing.fd && timing.data_bps < timing.nominal_bps)) {
    return ErrorCode::kInvalidArgument;
  }
  started_ = true;
  return ErrorCode::kOk;
}

ErrorCode LoopbackCanBus::End::transmit(const CanFrame& frame) {
  if (!started_) return ErrorCode::kNotOpen;
  if (!peer_->started_)
    return ErrorCode::kOk;  // nobody listening: the frame is on the wire, unacked
  return peer_->fifo_.push(frame) ? ErrorCode::kOk : ErrorCode::kWouldBlock;
}

ErrorCode LoopbackCanBus::End::receive(CanFrame& frame) {
  if (!started_) return ErrorCode::kNotOpen;
  return fifo_.pop(frame) ? ErrorCode::kOk : ErrorCode::kEmpty;
}

}  // namespace sftc::hal::cortex_m
