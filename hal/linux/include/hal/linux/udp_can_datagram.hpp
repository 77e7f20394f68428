#pragma once
// The wire format of the CAN-over-loopback transport, after ArduPilot's SITL CAN packet
// (AP_HAL_SITL/CAN_Multicast): packed little-endian
//   uint16 magic 0x2934 | uint16 crc16-ccitt(flags..data) | uint16 flags | uint32 id | uint8 len
// followed by len data bytes. flags: bit0 FD, bit1 BRS, bit2 extended id. Pure functions, so the
// format is testable without sockets.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"

namespace sftc::hal {

constexpr std::uint16_t kUdpCanMagic = 0x2934U;
constexpr std::size_t kUdpCanHeaderBytes = 11;
constexpr std::size_t kUdpCanMaxDatagramBytes = kUdpCanHeaderBytes + kMaxFdLen;

/// kInvalidFrame: header and CRC fine but the frame itself breaks CAN rules (e.g. id > 0x7FF).
enum class DatagramVerdict : std::uint8_t { kValid, kBadMagic, kBadCrc, kBadLength, kInvalidFrame };

/// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection ("123456789" -> 0x29B1).
std::uint16_t crc16_ccitt(const std::uint8_t* bytes, std::size_t count);

/// Writes the datagram for a valid frame into out; returns its size in bytes.
std::size_t encode_udp_can_datagram(const CanFrame& frame,
                                    std::array<std::uint8_t, kUdpCanMaxDatagramBytes>& out);

/// Parses size bytes; fills frame (timestamp untouched) only when the verdict is kValid.
DatagramVerdict decode_udp_can_datagram(const std::uint8_t* bytes, std::size_t size,
                                        CanFrame& frame);

}  // namespace sftc::hal
