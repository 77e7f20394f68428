#pragma once
// One classic or FD CAN frame as the firmware sees it: fixed size (no heap), the payload always
// 64 bytes of storage so a port never needs to know the frame kind up front.
#include <array>
#include <cstdint>

namespace sftc::hal {

constexpr std::uint32_t kMaxStandardId = 0x7FFU;
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFU;
constexpr std::uint8_t kMaxClassicLen = 8U;
constexpr std::uint8_t kMaxFdLen = 64U;

struct CanFrame {
  std::uint32_t id = 0;   ///< 11-bit or 29-bit identifier, without flag bits
  bool extended = false;  ///< 29-bit identifier
  bool fd = false;        ///< CAN FD frame (FDF)
  bool brs = false;       ///< FD bit-rate switch; only meaningful when fd
  bool esi = false;       ///< FD error state indicator (as received or logged); only when fd
  bool rtr = false;       ///< classic remote frame: len is the requested length, no data
  bool error = false;     ///< error frame (SocketCAN CAN_ERR_FLAG): id holds the error class bits
  std::uint8_t len = 0;   ///< payload bytes: 0..8 classic, FD lengths per fd_len_is_valid
  std::array<std::uint8_t, kMaxFdLen> data{};
  /// Receive time on the port's monotonic clock [us] (a udp recorder's port: the send time).
  std::uint64_t timestamp_us = 0;
};

/// DLC code (0..15) to payload length; codes 9..15 are the FD lengths 12..64 (ISO 11898-1).
constexpr std::uint8_t dlc_to_len(std::uint8_t dlc) {
  constexpr std::array<std::uint8_t, 16> kLen{0, 1,  2,  3,  4,  5,  6,  7,
                                              8, 12, 16, 20, 24, 32, 48, 64};
  return kLen[dlc & 0x0FU];
}

/// Smallest DLC whose length holds len bytes (as the kernel's can_fd_len2dlc: rounds up, so the
/// padding a driver adds is explicit); len > 64 maps to 15.
constexpr std::uint8_t len_to_dlc(std::uint8_t len) {
  for (std::uint8_t dlc = 0; dlc < 15U; ++dlc) {
    if (dlc_to_len(dlc) >= len) return dlc;
  }
  return 15U;
}

/// True when len is exactly one of the lengths a DLC can express for this frame kind.
constexpr bool frame_len_is_valid(std::uint8_t len, bool fd) {
  if (!fd) return len <= kMaxClassicLen;
  return len <= kMaxFdLen && dlc_to_len(len_to_dlc(len)) == len;
}

/// The checks every port applies before transmitting. Remote and error frames appear in logs
/// only: no port of this protocol transmits them.
constexpr bool frame_is_valid(const CanFrame& frame) {
  const std::uint32_t max_id = frame.extended ? kMaxExtendedId : kMaxStandardId;
  if (frame.id > max_id) return false;
  if ((frame.brs || frame.esi) && !frame.fd) return false;
  if (frame.rtr || frame.error) return false;
  return frame_len_is_valid(frame.len, frame.fd);
}

}  // namespace sftc::hal
