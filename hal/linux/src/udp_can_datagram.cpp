#include "hal/linux/udp_can_datagram.hpp"

#include <algorithm>

namespace sftc::hal {
namespace {

constexpr std::uint16_t kFlagFd = 1U << 0;
constexpr std::uint16_t kFlagBrs = 1U << 1;
constexpr std::uint16_t kFlagExtended = 1U << 2;
constexpr std::size_t kCrcOffset = 2;
constexpr std::size_t kFlagsOffset = 4;

void put_u16(std::uint8_t* out, std::uint16_t value) {
  out[0] = static_cast<std::uint8_t>(value & 0xFFU);
  out[1] = static_cast<std::uint8_t>(value >> 8);
}
void put_u32(std::uint8_t* out, std::uint32_t value) {
  for (std::size_t i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(value >> (8 * i));
}
std::uint16_t get_u16(const std::uint8_t* in) {
  return static_cast<std::uint16_t>(in[0] | (in[1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* in) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) value |= static_cast<std::uint32_t>(in[i]) << (8 * i);
  return value;
}
void put_u64(std::uint8_t* out, std::uint64_t value) {
  put_u32(out, static_cast<std::uint32_t>(value & 0xFFFFFFFFU));
  put_u32(out + 4, static_cast<std::uint32_t>(value >> 32));
}
std::uint64_t get_u64(const std::uint8_t* in) {
  return std::uint64_t{get_u32(in)} | (std::uint64_t{get_u32(in + 4)} << 32);
}
constexpr std::size_t kBurstCountOffset = 8;
constexpr std::size_t kBurstSentOffset = 9;

// A frame's flags, id and len: the same 7 bytes after a single datagram's CRC and before each
// frame of a burst.
void put_frame_header(std::uint8_t* out, const CanFrame& frame) {
  std::uint16_t flags = 0;
  if (frame.fd) flags |= kFlagFd;
  if (frame.brs) flags |= kFlagBrs;
  if (frame.extended) flags |= kFlagExtended;
  put_u16(out, flags);
  put_u32(out + 2, frame.id);
  out[6] = frame.len;
}
void get_frame_header(const std::uint8_t* in, CanFrame& frame) {
  const std::uint16_t flags = get_u16(in);
  frame.fd = (flags & kFlagFd) != 0;
  frame.brs = (flags & kFlagBrs) != 0;
  frame.extended = (flags & kFlagExtended) != 0;
  frame.id = get_u32(in + 2);
  frame.len = in[6];
}
static_assert(kUdpCanBurstFrameHeaderBytes == 7 && kUdpCanHeaderBytes == kFlagsOffset + 7,
              "a frame header is flags (2), id (4) and len (1) in both forms");
static_assert(kUdpCanBurstHeaderBytes == kBurstSentOffset + 8, "a burst's header ends at sent_ns");

}  // namespace

std::uint16_t crc16_ccitt(const std::uint8_t* bytes, std::size_t count) {
  std::uint16_t crc = 0xFFFFU;
  for (std::size_t i = 0; i < count; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (bytes[i] << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000U) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021U)
                                 : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::size_t encode_udp_can_datagram(const CanFrame& frame,
                                    std::array<std::uint8_t, kUdpCanMaxDatagramBytes>& out,
                                    std::uint32_t session) {
  const std::size_t header = kUdpCanHeaderBytes + (session != 0 ? kUdpCanSessionBytes : 0);
  put_u16(&out[0], session != 0 ? kUdpCanSessionMagic : kUdpCanMagic);
  put_frame_header(&out[kFlagsOffset], frame);
  if (session != 0) put_u32(&out[kUdpCanHeaderBytes], session);
  std::copy_n(frame.data.begin(), frame.len, out.begin() + static_cast<std::ptrdiff_t>(header));
  const std::size_t size = header + frame.len;
  put_u16(&out[kCrcOffset], crc16_ccitt(&out[kFlagsOffset], size - kFlagsOffset));
  return size;
}

DatagramVerdict decode_udp_can_datagram(const std::uint8_t* bytes, std::size_t size,
                                        CanFrame& frame, std::uint32_t session) {
  if (size < kUdpCanHeaderBytes) return DatagramVerdict::kBadLength;
  const std::uint16_t magic = get_u16(bytes);
  if (magic != kUdpCanMagic && magic != kUdpCanSessionMagic) return DatagramVerdict::kBadMagic;
  const bool tagged = magic == kUdpCanSessionMagic;
  const std::size_t header = kUdpCanHeaderBytes + (tagged ? kUdpCanSessionBytes : 0);
  const std::uint8_t len = bytes[10];
  // A length past 64 would copy past the frame's data (its bytes can be there: the port's buffer
  // holds one byte more than the largest datagram, so that an oversize one shows).
  if (len > kMaxFdLen || size != header + len) return DatagramVerdict::kBadLength;
  if (get_u16(bytes + kCrcOffset) != crc16_ccitt(bytes + kFlagsOffset, size - kFlagsOffset)) {
    return DatagramVerdict::kBadCrc;
  }
  // Whole and intact, but another run's (or untagged where a session is expected): foreign.
  if ((tagged ? get_u32(bytes + kUdpCanHeaderBytes) : 0U) != session) {
    return DatagramVerdict::kForeignSession;
  }
  CanFrame decoded;
  get_frame_header(bytes + kFlagsOffset, decoded);
  std::copy_n(bytes + header, len, decoded.data.begin());
  // A CRC-correct datagram can still carry an impossible frame (a buggy or hostile sender).
  if (!frame_is_valid(decoded)) return DatagramVerdict::kInvalidFrame;
  decoded.timestamp_us = frame.timestamp_us;
  frame = decoded;
  return DatagramVerdict::kValid;
}

std::size_t encode_udp_can_burst(const CanFrame* frames, std::size_t count,
                                 std::array<std::uint8_t, kUdpCanMaxBurstBytes>& out,
                                 std::uint32_t session, std::uint64_t sent_ns) {
  count = std::min(count, kUdpCanMaxBurstFrames);  // the contract's bound; out holds no more
  put_u16(&out[0], kUdpCanBurstMagic);
  put_u32(&out[4], session);
  out[kBurstCountOffset] = static_cast<std::uint8_t>(count);
  put_u64(&out[kBurstSentOffset], sent_ns);
  std::size_t at = kUdpCanBurstHeaderBytes;
  for (std::size_t f = 0; f < count; ++f) {
    put_frame_header(&out[at], frames[f]);
    at += kUdpCanBurstFrameHeaderBytes;
    std::copy_n(frames[f].data.begin(), frames[f].len,
                out.begin() + static_cast<std::ptrdiff_t>(at));
    at += frames[f].len;
  }
  put_u16(&out[kCrcOffset], crc16_ccitt(&out[4], at - 4));
  return at;
}

DatagramVerdict decode_udp_can_burst(const std::uint8_t* bytes, std::size_t size,
                                     std::array<CanFrame, kUdpCanMaxBurstFrames>& frames,
                                     std::size_t& count, std::uint32_t session,
                                     std::uint64_t& sent_ns) {
  if (size < kUdpCanBurstHeaderBytes) return DatagramVerdict::kBadLength;
  if (get_u16(bytes) != kUdpCanBurstMagic) return DatagramVerdict::kBadMagic;
  const std::size_t n = bytes[kBurstCountOffset];
  if (n == 0 || n > kUdpCanMaxBurstFrames) return DatagramVerdict::kBadLength;
  // The frames' lengths must add up to the datagram's exactly.
  std::size_t at = kUdpCanBurstHeaderBytes;
  for (std::size_t f = 0; f < n; ++f) {
    if (size < at + kUdpCanBurstFrameHeaderBytes || bytes[at + 6] > kMaxFdLen) {
      return DatagramVerdict::kBadLength;
    }
    at += kUdpCanBurstFrameHeaderBytes + bytes[at + 6];
  }
  if (at != size) return DatagramVerdict::kBadLength;
  if (get_u16(bytes + kCrcOffset) != crc16_ccitt(bytes + 4, size - 4)) {
    return DatagramVerdict::kBadCrc;
  }
  if (get_u32(bytes + 4) != session) return DatagramVerdict::kForeignSession;
  std::array<CanFrame, kUdpCanMaxBurstFrames> decoded{};
  at = kUdpCanBurstHeaderBytes;
  for (std::size_t f = 0; f < n; ++f) {
    CanFrame& d = decoded[f];
    get_frame_header(bytes + at, d);
    at += kUdpCanBurstFrameHeaderBytes;
    std::copy_n(bytes + at, d.len, d.data.begin());
    at += d.len;
    if (!frame_is_valid(d)) return DatagramVerdict::kInvalidFrame;
    d.timestamp_us = frames[f].timestamp_us;
  }
  frames = decoded;
  count = n;
  sent_ns = get_u64(bytes + kBurstSentOffset);
  return DatagramVerdict::kValid;
}

}  // namespace sftc::hal
