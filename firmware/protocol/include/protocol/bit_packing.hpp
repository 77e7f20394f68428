#pragma once
// Little-endian (Intel, DBC "@1") bit packing: signal bit i lives in payload bit start_bit + i,
// payload bit k being bit (k % 8) of byte k / 8 — the DBC numbering for @1 signals.
#include <cstddef>
#include <cstdint>

namespace sftc::protocol {

/// Writes the low `length_bits` (1..64) of `raw` at `start_bit`; other bits are untouched.
/// Returns false (and writes nothing) if the field does not fit in `size_bytes`.
bool pack_le(std::uint8_t* data, std::size_t size_bytes, std::uint16_t start_bit,
             std::uint8_t length_bits, std::uint64_t raw);

/// Reads `length_bits` (1..64) from `start_bit` as an unsigned value; 0 if the field does not fit.
std::uint64_t unpack_le(const std::uint8_t* data, std::size_t size_bytes, std::uint16_t start_bit,
                        std::uint8_t length_bits);

/// Two's-complement interpretation of the low `length_bits` (1..64) of `raw`.
constexpr std::int64_t sign_extend(std::uint64_t raw, std::uint8_t length_bits) {
  if (length_bits >= 64U) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign_bit = std::uint64_t{1} << (length_bits - 1U);
  const std::uint64_t mask = (std::uint64_t{1} << length_bits) - 1U;
  const std::uint64_t value = raw & mask;
  return (value & sign_bit) != 0U ? static_cast<std::int64_t>(value | ~mask)
                                  : static_cast<std::int64_t>(value);
}

}  // namespace sftc::protocol
