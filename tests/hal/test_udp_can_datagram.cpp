#include <catch2/catch.hpp>

#include <cstring>

#include "frame_fixtures.hpp"
#include "hal/linux/udp_can_datagram.hpp"

using namespace sftc::hal;
using sftc::hal::test::classic_frame;
using sftc::hal::test::fd64_frame;
using sftc::hal::test::same_frame;

TEST_CASE("CAN datagram crc16 is CRC-16/CCITT-FALSE") {
  // Property: the catalogue check value of CRC-16/CCITT-FALSE over "123456789" is 0x29B1.
  constexpr char kCheckInput[] = "123456789";
  CHECK(crc16_ccitt(reinterpret_cast<const std::uint8_t*>(kCheckInput), 9) == 0x29B1);
}

TEST_CASE("CAN datagram header is packed little-endian with magic 0x2934") {
  // Property: byte layout magic|crc|flags|id|len|data, flags bit0 FD, bit1 BRS, bit2 extended.
  std::array<std::uint8_t, kUdpCanMaxDatagramBytes> bytes{};
  const std::size_t size = encode_udp_can_datagram(fd64_frame(0x12345678 & kMaxExtendedId), bytes);
  CHECK(size == kUdpCanHeaderBytes + 64);
  CHECK(bytes[0] == 0x34);
  CHECK(bytes[1] == 0x29);
  CHECK(bytes[4] == 0x07);  // FD | BRS | extended
  CHECK(bytes[6] == 0x78);
  CHECK(bytes[9] == 0x12);
  CHECK(bytes[10] == 64);
}

TEST_CASE("CAN datagram round trip keeps a 64-byte FD frame and a classic frame") {
  // Property: decode(encode(f)) == f for classic and FD frames.
  for (const CanFrame& sent : {classic_frame(0x7FF), fd64_frame(0x1FFFFFFF)}) {
    std::array<std::uint8_t, kUdpCanMaxDatagramBytes> bytes{};
    const std::size_t size = encode_udp_can_datagram(sent, bytes);
    CanFrame received;
    REQUIRE(decode_udp_can_datagram(bytes.data(), size, received) == DatagramVerdict::kValid);
    CHECK(same_frame(received, sent));
  }
}

TEST_CASE("CAN datagram decoder names what is wrong with a damaged datagram") {
  // Property: wrong magic, a flipped data bit, a size that disagrees with len, and a CRC-correct
  // impossible frame are each rejected with their own verdict.
  std::array<std::uint8_t, kUdpCanMaxDatagramBytes> bytes{};
  const std::size_t size = encode_udp_can_datagram(classic_frame(0x100), bytes);
  CanFrame received;
  SECTION("wrong magic") {
    bytes[0] ^= 0xFFU;
    CHECK(decode_udp_can_datagram(bytes.data(), size, received) == DatagramVerdict::kBadMagic);
  }
  SECTION("flipped payload bit") {
    bytes[kUdpCanHeaderBytes] ^= 0x01U;
    CHECK(decode_udp_can_datagram(bytes.data(), size, received) == DatagramVerdict::kBadCrc);
  }
  SECTION("size disagrees with len") {
    CHECK(decode_udp_can_datagram(bytes.data(), size - 1, received) == DatagramVerdict::kBadLength);
    CHECK(decode_udp_can_datagram(bytes.data(), 3, received) == DatagramVerdict::kBadLength);
  }
  SECTION("classic frame claiming 12 bytes") {
    CanFrame fd12 = classic_frame(0x100);
    fd12.fd = true;
    fd12.len = 12;
    const std::size_t fd_size = encode_udp_can_datagram(fd12, bytes);
    bytes[4] = 0;  // clear the FD flag, then fix the CRC so only the frame rule is broken
    const std::uint16_t crc = crc16_ccitt(&bytes[4], fd_size - 4);
    bytes[2] = static_cast<std::uint8_t>(crc & 0xFFU);
    bytes[3] = static_cast<std::uint8_t>(crc >> 8);
    CHECK(decode_udp_can_datagram(bytes.data(), fd_size, received) ==
          DatagramVerdict::kInvalidFrame);
  }
}

TEST_CASE("CAN datagram with a session id is valid only for that session") {
  // Property (issue 12): a session datagram (magic 0x2935, uint32 session inside the CRC)
  // decodes for its own session only; another session's, and a plain datagram where a session is
  // expected (and the reverse), are kForeignSession, never a frame.
  std::array<std::uint8_t, kUdpCanMaxDatagramBytes> bytes{};
  const CanFrame sent = fd64_frame(0x100);
  const std::size_t size = encode_udp_can_datagram(sent, bytes, 0xA1B2C3D4U);
  CHECK(size == kUdpCanHeaderBytes + kUdpCanSessionBytes + 64);
  CHECK(bytes[0] == 0x35);
  CHECK(bytes[1] == 0x29);
  CanFrame received;
  REQUIRE(decode_udp_can_datagram(bytes.data(), size, received, 0xA1B2C3D4U) ==
          DatagramVerdict::kValid);
  CHECK(same_frame(received, sent));
  CHECK(decode_udp_can_datagram(bytes.data(), size, received, 0xA1B2C3D5U) ==
        DatagramVerdict::kForeignSession);
  CHECK(decode_udp_can_datagram(bytes.data(), size, received, 0) ==
        DatagramVerdict::kForeignSession);
  const std::size_t plain = encode_udp_can_datagram(sent, bytes);
  CHECK(decode_udp_can_datagram(bytes.data(), plain, received, 7) ==
        DatagramVerdict::kForeignSession);
  // The session is inside the CRC: a changed id byte is damage, not another session.
  encode_udp_can_datagram(sent, bytes, 5);
  bytes[kUdpCanHeaderBytes] ^= 0x01U;
  CHECK(decode_udp_can_datagram(bytes.data(), size, received, 4) == DatagramVerdict::kBadCrc);
}

TEST_CASE("CAN datagram with a length past 64 is refused without reading past the frame") {
  // Property: a CRC-correct datagram whose len byte exceeds 64 (and whose size matches it, as a
  // hostile sender can make it) is kBadLength, not copied into the frame.
  std::array<std::uint8_t, kUdpCanHeaderBytes + 69> bytes{};
  bytes[0] = 0x34;
  bytes[1] = 0x29;
  bytes[10] = 69;
  const std::uint16_t crc = crc16_ccitt(&bytes[4], bytes.size() - 4);
  bytes[2] = static_cast<std::uint8_t>(crc & 0xFFU);
  bytes[3] = static_cast<std::uint8_t>(crc >> 8);
  CanFrame frame;
  CHECK(decode_udp_can_datagram(bytes.data(), bytes.size(), frame) == DatagramVerdict::kBadLength);
}

TEST_CASE("CAN burst datagram carries up to four frames of its session and its send time") {
  // Property: decode_burst(encode_burst(f1..fn, t)) == f1..fn and t for n = 1..4 (classic, FD
  // 64, extended), with magic 0x2937 and the layout
  // magic|crc|session|count|sent_ns|(flags|id|len|data)*, sent_ns little-endian.
  const std::array<CanFrame, 4> sent{classic_frame(0x101), fd64_frame(0x1FFFFFFF),
                                     classic_frame(0x7FF), fd64_frame(0x123)};
  constexpr std::uint64_t kSent_ns = 0x0123456789ABCDEFULL;
  for (std::size_t n = 1; n <= sent.size(); ++n) {
    std::array<std::uint8_t, kUdpCanMaxBurstBytes> bytes{};
    const std::size_t size = encode_udp_can_burst(sent.data(), n, bytes, 0xA5A5A5A5U, kSent_ns);
    CHECK(bytes[0] == 0x37);
    CHECK(bytes[1] == 0x29);
    CHECK(bytes[4] == 0xA5);
    CHECK(bytes[8] == n);
    CHECK(bytes[9] == 0xEF);
    CHECK(bytes[16] == 0x01);
    std::array<CanFrame, kUdpCanMaxBurstFrames> got{};
    std::size_t count = 0;
    std::uint64_t sent_ns = 0;
    REQUIRE(decode_udp_can_burst(bytes.data(), size, got, count, 0xA5A5A5A5U, sent_ns) ==
            DatagramVerdict::kValid);
    REQUIRE(count == n);
    CHECK(sent_ns == kSent_ns);
    for (std::size_t i = 0; i < n; ++i) CHECK(same_frame(got[i], sent[i]));
  }
  std::size_t expected = kUdpCanBurstHeaderBytes;
  for (const CanFrame& f : sent) expected += kUdpCanBurstFrameHeaderBytes + f.len;
  std::array<std::uint8_t, kUdpCanMaxBurstBytes> bytes{};
  CHECK(encode_udp_can_burst(sent.data(), 4, bytes, 1, 0) == expected);
}

TEST_CASE("CAN burst decoder names what is wrong with a damaged or foreign burst") {
  // Property: a flipped bit is kBadCrc, another session kForeignSession, a count of 0 or 5, a
  // missing or extra byte or a frame length past 64 kBadLength, a single-frame datagram
  // kBadMagic, and a CRC-correct impossible frame kInvalidFrame; none fills the frames.
  const std::array<CanFrame, 2> sent{classic_frame(0x101), classic_frame(0x102)};
  std::array<std::uint8_t, kUdpCanMaxBurstBytes> good{};
  const std::size_t size = encode_udp_can_burst(sent.data(), sent.size(), good, 7, 42);
  std::array<CanFrame, kUdpCanMaxBurstFrames> got{};
  std::size_t count = 0;
  std::uint64_t sent_ns = 0;
  const auto verdict = [&](const std::uint8_t* bytes, std::size_t n, std::uint32_t session = 7) {
    return decode_udp_can_burst(bytes, n, got, count, session, sent_ns);
  };
  const auto with_crc = [&](std::array<std::uint8_t, kUdpCanMaxBurstBytes> b, std::size_t n) {
    const std::uint16_t crc = crc16_ccitt(&b[4], n - 4);
    b[2] = static_cast<std::uint8_t>(crc & 0xFFU);
    b[3] = static_cast<std::uint8_t>(crc >> 8);
    return b;
  };
  for (const std::size_t at : {std::size_t{12}, std::size_t{20}}) {  // sent_ns, a frame's id
    auto flipped = good;
    flipped[at] ^= 0x10U;
    CHECK(verdict(flipped.data(), size) == DatagramVerdict::kBadCrc);
  }
  CHECK(verdict(good.data(), size, 8) == DatagramVerdict::kForeignSession);
  CHECK(verdict(good.data(), size - 1) == DatagramVerdict::kBadLength);
  CHECK(verdict(good.data(), size + 1) == DatagramVerdict::kBadLength);
  CHECK(verdict(good.data(), 5) == DatagramVerdict::kBadLength);
  for (const int n : {0, 5}) {
    auto b = good;
    b[8] = static_cast<std::uint8_t>(n);
    CHECK(verdict(b.data(), size) == DatagramVerdict::kBadLength);
  }
  auto long_frame = good;
  long_frame[kUdpCanBurstHeaderBytes + 6] = 65;
  CHECK(verdict(with_crc(long_frame, size).data(), size) == DatagramVerdict::kBadLength);
  auto bad_id = good;
  bad_id[kUdpCanBurstHeaderBytes + 2] = 0x00;
  bad_id[kUdpCanBurstHeaderBytes + 3] = 0x08;  // id 0x800 in an 11-bit frame
  CHECK(verdict(with_crc(bad_id, size).data(), size) == DatagramVerdict::kInvalidFrame);
  CHECK(count == 0);
  std::array<std::uint8_t, kUdpCanMaxDatagramBytes> single{};
  const std::size_t single_size = encode_udp_can_datagram(sent[0], single, 7);
  CHECK(verdict(single.data(), single_size) == DatagramVerdict::kBadMagic);
  CHECK(sent_ns == 0);
  CHECK(verdict(good.data(), size) == DatagramVerdict::kValid);
  CHECK(count == 2);
  CHECK(sent_ns == 42);
}
