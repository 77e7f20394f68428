// Little-endian (DBC @1) bit packing (protocol/bit_packing.hpp).
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>

#include "protocol/bit_packing.hpp"

using sftc::protocol::pack_le;
using sftc::protocol::sign_extend;
using sftc::protocol::unpack_le;

TEST_CASE("an Intel signal crossing bytes lands LSB first at its start bit") {
  // Property: DBC @1 numbering — 0x3FFFF (18 ones) at start bit 12 fills bits 12..29: the high
  // nibble of byte 1, bytes 2 and 3 except bits 30, 31.
  std::array<std::uint8_t, 4> data{};
  REQUIRE(pack_le(data.data(), data.size(), 12, 18, 0x3FFFFU));
  CHECK(data == std::array<std::uint8_t, 4>{0x00, 0xF0, 0xFF, 0x3F});
}

TEST_CASE("packing a field leaves the neighbouring bits untouched") {
  // Property: pack_le is a masked write.
  std::array<std::uint8_t, 3> data{0xFF, 0xFF, 0xFF};
  REQUIRE(pack_le(data.data(), data.size(), 4, 8, 0x00U));
  CHECK(data == std::array<std::uint8_t, 3>{0x0F, 0xF0, 0xFF});
}

TEST_CASE("unpack returns what pack wrote, for every width up to 64 bits") {
  // Property: round trip at odd offsets, including the full 64-bit field.
  for (std::uint8_t width = 1; width <= 64; ++width) {
    std::array<std::uint8_t, 10> data{};
    const std::uint64_t value =
        0xA5C3F00F1234567FULL & (width == 64 ? ~0ULL : ((1ULL << width) - 1U));
    REQUIRE(pack_le(data.data(), data.size(), 5, width, value));
    CHECK(unpack_le(data.data(), data.size(), 5, width) == value);
  }
}

TEST_CASE("a field that does not fit the payload is refused") {
  // Property: no write past the end (start 60, length 5 needs 65 bits of an 8-byte payload).
  std::array<std::uint8_t, 8> data{};
  CHECK_FALSE(pack_le(data.data(), data.size(), 60, 5, 1U));
  CHECK(unpack_le(data.data(), data.size(), 60, 5) == 0U);
}

TEST_CASE("sign extension reads two's complement raw fields") {
  // Property: the top bit of the field is the sign.
  CHECK(sign_extend(0x3FFFFU, 18) == -1);
  CHECK(sign_extend(0x20000U, 18) == -131072);
  CHECK(sign_extend(0x1FFFFU, 18) == 131071);
  CHECK(sign_extend(0x1000U, 13) == -4096);
}
