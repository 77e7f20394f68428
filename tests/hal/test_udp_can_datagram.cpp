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
