#pragma once
// An empty CAN frame shaped by its DBC descriptor (id, FD + bit-rate switch, length), ready for
// protocol::encode to fill: one place for how the DBC maps onto hal::CanFrame.
#include "hal/can_frame.hpp"
#include "protocol/suspension_dbc.hpp"

namespace sftc::app {

inline hal::CanFrame frame_for(const protocol::FrameDescriptor& d) {
  hal::CanFrame f;
  f.id = d.can_id;
  f.fd = d.is_fd;
  f.brs = d.is_fd;
  f.len = d.length_bytes;
  return f;
}

}  // namespace sftc::app
