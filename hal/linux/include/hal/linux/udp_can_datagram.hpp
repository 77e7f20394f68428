#pragma once
// The wire format of the CAN-over-loopback transport, after ArduPilot's SITL CAN packet
// (AP_HAL_SITL/CAN_Multicast): packed little-endian
//   uint16 magic 0x2934 | uint16 crc16-ccitt(flags..data) | uint16 flags | uint32 id | uint8 len
// followed by len data bytes. flags: bit0 FD, bit1 BRS, bit2 extended id. A bus with a session id
// (a run's own bus, issue 12) uses magic 0x2935 and a uint32 session after len, inside the CRC, so
// a datagram of another run (or of a process without the id) is told apart and dropped.
// On a session bus a sender gives each peer a send's frames as one burst instead: one datagram of
// up to kUdpCanMaxBurstFrames frames, packed little-endian
//   uint16 magic 0x2937 | uint16 crc16-ccitt(session..end) | uint32 session | uint8 count |
//   uint64 sent_ns
// then count × (uint16 flags | uint32 id | uint8 len | len data bytes), so a peer costs the
// sender one datagram per send, not one per frame (0x2935 datagrams are still received).
// sent_ns is the sender's CLOCK_MONOTONIC when it sent (a session bus is on one machine: one
// clock): a recorder orders the bus by it, so an answer never precedes what it answers however
// the datagrams reach it. (0x2936 was the burst without sent_ns.) Pure functions, so the format
// is testable without sockets.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"

namespace sftc::hal {

constexpr std::uint16_t kUdpCanMagic = 0x2934U;
constexpr std::size_t kUdpCanHeaderBytes = 11;
constexpr std::uint16_t kUdpCanSessionMagic = 0x2935U;
constexpr std::size_t kUdpCanSessionBytes = 4;
constexpr std::size_t kUdpCanMaxDatagramBytes =
    kUdpCanHeaderBytes + kUdpCanSessionBytes + kMaxFdLen;
constexpr std::uint16_t kUdpCanBurstMagic = 0x2937U;
constexpr std::size_t kUdpCanMaxBurstFrames = 4;
constexpr std::size_t kUdpCanBurstHeaderBytes = 17;      ///< magic, crc, session, count, sent_ns
constexpr std::size_t kUdpCanBurstFrameHeaderBytes = 7;  ///< flags, id, len
constexpr std::size_t kUdpCanMaxBurstBytes =
    kUdpCanBurstHeaderBytes + kUdpCanMaxBurstFrames * (kUdpCanBurstFrameHeaderBytes + kMaxFdLen);

/// kInvalidFrame: header and CRC fine but the frame itself breaks CAN rules (e.g. id > 0x7FF).
/// kForeignSession: a well-formed datagram of another session (or of none when one is expected).
enum class DatagramVerdict : std::uint8_t {
  kValid,
  kBadMagic,
  kBadCrc,
  kBadLength,
  kInvalidFrame,
  kForeignSession
};

/// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection ("123456789" -> 0x29B1).
std::uint16_t crc16_ccitt(const std::uint8_t* bytes, std::size_t count);

/// Writes the datagram for a valid frame into out; returns its size in bytes. Session 0: the
/// plain format; otherwise the session format carrying `session`.
std::size_t encode_udp_can_datagram(const CanFrame& frame,
                                    std::array<std::uint8_t, kUdpCanMaxDatagramBytes>& out,
                                    std::uint32_t session = 0);

/// Parses size bytes; fills frame (timestamp untouched) only when the verdict is kValid. A
/// datagram is valid only in the format and with the session the receiver expects (0: plain).
DatagramVerdict decode_udp_can_datagram(const std::uint8_t* bytes, std::size_t size,
                                        CanFrame& frame, std::uint32_t session = 0);

/// Writes the burst of frames[0..count) (1..kUdpCanMaxBurstFrames valid frames, session != 0),
/// sent at sent_ns, into out; returns its size in bytes.
std::size_t encode_udp_can_burst(const CanFrame* frames, std::size_t count,
                                 std::array<std::uint8_t, kUdpCanMaxBurstBytes>& out,
                                 std::uint32_t session, std::uint64_t sent_ns);

/// Parses a burst of `session`; fills frames[0..count) (timestamps untouched) and sent_ns only
/// when the verdict is kValid. kBadMagic for any other format (a single-frame datagram included).
DatagramVerdict decode_udp_can_burst(const std::uint8_t* bytes, std::size_t size,
                                     std::array<CanFrame, kUdpCanMaxBurstFrames>& frames,
                                     std::size_t& count, std::uint32_t session,
                                     std::uint64_t& sent_ns);

}  // namespace sftc::hal
