// CRC-8 SAE J1850 (protocol/crc8_j1850.hpp) against the AUTOSAR SWS CRC Library check values.
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "protocol/crc8_j1850.hpp"

namespace {

struct CheckValue {
  std::vector<std::uint8_t> data;
  std::uint8_t crc;
};

}  // namespace

TEST_CASE("CRC-8 SAE J1850 reproduces the AUTOSAR check values") {
  // Property: Crc_CalculateCRC8 (poly 0x1D, init 0xFF, xor-out 0xFF) of the spec's test vectors;
  // each value was recomputed independently (bitwise Python) before being written here.
  const std::vector<CheckValue> vectors = {
      {{0x00, 0x00, 0x00, 0x00}, 0x59},
      {{0xF2, 0x01, 0x83}, 0x37},
      {{0x0F, 0xAA, 0x00, 0x55}, 0x79},
      {{0x00, 0xFF, 0x55, 0x11}, 0xB8},
      {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 0xCB},
      {{0x92, 0x6B, 0x55}, 0x8C},
      {{0xFF, 0xFF, 0xFF, 0xFF}, 0x74},
  };
  for (const CheckValue& vector : vectors) {
    CHECK(sftc::protocol::crc8_j1850(vector.data.data(), vector.data.size()) == vector.crc);
  }
}

TEST_CASE("CRC-8 SAE J1850 of ASCII 123456789 is the catalogue check value 0x4B") {
  // Property: the standard CRC catalogue's "check" for CRC-8/SAE-J1850.
  const std::vector<std::uint8_t> ascii = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(sftc::protocol::crc8_j1850(ascii.data(), ascii.size()) == 0x4B);
}

TEST_CASE("CRC-8 computed in pieces equals the CRC of the whole block") {
  // Property: update() chains, so data ID and payload need not be contiguous.
  const std::vector<std::uint8_t> data = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  std::uint8_t reg =
      sftc::protocol::crc8_j1850_update(sftc::protocol::kCrc8J1850Init, data.data(), 4);
  reg = sftc::protocol::crc8_j1850_update(reg, data.data() + 4, data.size() - 4);
  CHECK(static_cast<std::uint8_t>(reg ^ sftc::protocol::kCrc8J1850XorOut) ==
        sftc::protocol::crc8_j1850(data.data(), data.size()));
}
