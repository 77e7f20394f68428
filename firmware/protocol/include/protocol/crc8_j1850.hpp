#pragma once
// CRC-8 SAE J1850 as AUTOSAR Crc_CalculateCRC8: width 8, polynomial 0x1D, initial value 0xFF,
// final XOR 0xFF, no reflection. Check value for ASCII "123456789": 0x4B.
#include <cstddef>
#include <cstdint>

namespace sftc::protocol {

constexpr std::uint8_t kCrc8J1850Polynomial = 0x1DU;
constexpr std::uint8_t kCrc8J1850Init = 0xFFU;
constexpr std::uint8_t kCrc8J1850XorOut = 0xFFU;

/// Feeds `size_bytes` bytes into a running CRC register (no initial value, no final XOR applied),
/// so a CRC can be computed over data that is not contiguous (data ID, then payload).
std::uint8_t crc8_j1850_update(std::uint8_t crc_register, const std::uint8_t* data,
                               std::size_t size_bytes);

/// The complete CRC of one contiguous block (init 0xFF, final XOR 0xFF).
std::uint8_t crc8_j1850(const std::uint8_t* data, std::size_t size_bytes);

}  // namespace sftc::protocol
