#pragma once
// Frames the HAL tests send: a classic one and a full 64-byte FD one with a counting payload.
#include "hal/can_frame.hpp"

namespace sftc::hal::test {

inline CanFrame classic_frame(std::uint32_t id, std::uint8_t first_byte = 0xA5) {
  CanFrame frame;
  frame.id = id;
  frame.len = 2;
  frame.data[0] = first_byte;
  frame.data[1] = 0x5A;
  return frame;
}

inline CanFrame fd64_frame(std::uint32_t id) {
  CanFrame frame;
  frame.id = id;
  frame.extended = true;
  frame.fd = true;
  frame.brs = true;
  frame.len = kMaxFdLen;
  for (std::uint8_t i = 0; i < kMaxFdLen; ++i)
    frame.data[i] = static_cast<std::uint8_t>(i * 3U + 1U);
  return frame;
}

/// Same content, ignoring the receive timestamp.
inline bool same_frame(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.extended == b.extended && a.fd == b.fd && a.brs == b.brs &&
         a.len == b.len && a.data == b.data;
}

}  // namespace sftc::hal::test
