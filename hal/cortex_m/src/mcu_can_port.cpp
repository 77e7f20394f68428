#include "hal/cortex_m/mcu_can_port.hpp"

namespace sftc::hal::cortex_m {

ErrorCode McuCanPort::send(const CanFrame& frame) {
  if (!frame_is_valid(frame)) {
    ++counters_.errors;
    return ErrorCode::kInvalidFrame;
  }
  const ErrorCode rc = driver_.transmit(frame);
  if (rc == ErrorCode::kOk) {
    ++counters_.tx;
  } else if (rc == ErrorCode::kWouldBlock) {
    ++counters_.tx_dropped;
  }
  return rc;
}

void McuCanPort::on_rx_interrupt() {
  CanFrame frame;
  while (driver_.receive(frame) == ErrorCode::kOk) {
    frame.timestamp_us = clock_.now_us();
    if (!rx_.push(frame)) ++counters_.rx_dropped;
  }
}

ErrorCode McuCanPort::receive(CanFrame& frame) {
  if (rx_.size() == 0) on_rx_interrupt();  // polling use: nothing queued by an interrupt yet
  if (!rx_.pop(frame)) return ErrorCode::kEmpty;
  ++counters_.rx;
  return ErrorCode::kOk;
}

}  // namespace sftc::hal::cortex_m
