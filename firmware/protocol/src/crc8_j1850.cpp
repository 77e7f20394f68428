#include "protocol/crc8_j1850.hpp"

#include <array>

namespace sftc::protocol {
namespace {

constexpr std::size_t kTableSize = 256U;
constexpr std::uint32_t kBitsPerByte = 8U;
constexpr std::uint32_t kTopBit = 0x80U;

/// Byte-wise table of the MSB-first CRC: table[b] = register after shifting b through 8 steps.
constexpr std::array<std::uint8_t, kTableSize> make_table() {
  std::array<std::uint8_t, kTableSize> table{};
  for (std::size_t byte = 0; byte < kTableSize; ++byte) {
    auto reg = static_cast<std::uint32_t>(byte);
    for (std::uint32_t bit = 0; bit < kBitsPerByte; ++bit) {
      reg = (reg & kTopBit) != 0U ? ((reg << 1U) ^ kCrc8J1850Polynomial) : (reg << 1U);
      reg &= 0xFFU;
    }
    table[byte] = static_cast<std::uint8_t>(reg);
  }
  return table;
}

constexpr std::array<std::uint8_t, kTableSize> kTable = make_table();

}  // namespace

std::uint8_t crc8_j1850_update(std::uint8_t crc_register, const std::uint8_t* data,
                               std::size_t size_bytes) {
  if (data == nullptr) return crc_register;
  std::uint8_t reg = crc_register;
  for (std::size_t i = 0; i < size_bytes; ++i) {
    reg = kTable[static_cast<std::uint8_t>(reg ^ data[i])];
  }
  return reg;
}

std::uint8_t crc8_j1850(const std::uint8_t* data, std::size_t size_bytes) {
  return static_cast<std::uint8_t>(crc8_j1850_update(kCrc8J1850Init, data, size_bytes) ^
                                   kCrc8J1850XorOut);
}

}  // namespace sftc::protocol
