#include "hal/inmemory/in_memory_bus.hpp"

namespace sftc::hal {

CanPort* InMemoryBus::attach(bool receive_own_messages) {
  if (attached_ == kMaxEndpoints) return nullptr;
  Endpoint& endpoint = endpoints_[attached_++];
  endpoint.bus_ = this;
  endpoint.receive_own_ = receive_own_messages;
  return &endpoint;
}

void InMemoryBus::deliver(const Endpoint& sender, const CanFrame& frame) {
  CanFrame stamped = frame;
  stamped.timestamp_us = clock_.now_us();
  for (std::size_t i = 0; i < attached_; ++i) {
    Endpoint& receiver = endpoints_[i];
    if (&receiver == &sender && !receiver.receive_own_) continue;
    receiver.enqueue(stamped);
  }
}

ErrorCode InMemoryBus::Endpoint::send(const CanFrame& frame) {
  if (!frame_is_valid(frame)) return ErrorCode::kInvalidFrame;
  if (bus_->state_ == BusState::kBusOff) return ErrorCode::kBusOff;
  bus_->deliver(*this, frame);
  ++counters_.tx;
  return ErrorCode::kOk;
}

ErrorCode InMemoryBus::Endpoint::receive(CanFrame& frame) {
  if (!rx_.pop(frame)) return ErrorCode::kEmpty;
  ++counters_.rx;
  return ErrorCode::kOk;
}

void InMemoryBus::Endpoint::enqueue(const CanFrame& frame) {
  // A full queue drops the newest frame, as a controller's RX FIFO overrun does; the count is the
  // only trace, so it must never be skipped.
  if (!rx_.push(frame)) ++counters_.rx_dropped;
}

}  // namespace sftc::hal
