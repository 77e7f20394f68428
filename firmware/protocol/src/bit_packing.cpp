#include "protocol/bit_packing.hpp"

namespace sftc::protocol {
namespace {

constexpr std::uint32_t kBitsPerByte = 8U;
constexpr std::uint8_t kMaxFieldBits = 64U;

bool field_fits(std::size_t size_bytes, std::uint16_t start_bit, std::uint8_t length_bits) {
  return length_bits >= 1U && length_bits <= kMaxFieldBits &&
         std::uint32_t{start_bit} + length_bits <= size_bytes * kBitsPerByte;
}

}  // namespace

bool pack_le(std::uint8_t* data, std::size_t size_bytes, std::uint16_t start_bit,
             std::uint8_t length_bits, std::uint64_t raw) {
  if (data == nullptr || !field_fits(size_bytes, start_bit, length_bits)) return false;
  for (std::uint32_t i = 0; i < length_bits; ++i) {
    const std::uint32_t bit = std::uint32_t{start_bit} + i;
    const auto mask = static_cast<std::uint8_t>(1U << (bit % kBitsPerByte));
    std::uint8_t& byte = data[bit / kBitsPerByte];
    if (((raw >> i) & 1U) != 0U) {
      byte = static_cast<std::uint8_t>(byte | mask);
    } else {
      byte = static_cast<std::uint8_t>(byte & static_cast<std::uint8_t>(~mask));
    }
  }
  return true;
}

std::uint64_t unpack_le(const std::uint8_t* data, std::size_t size_bytes, std::uint16_t start_bit,
                        std::uint8_t length_bits) {
  if (data == nullptr || !field_fits(size_bytes, start_bit, length_bits)) return 0U;
  std::uint64_t raw = 0U;
  for (std::uint32_t i = 0; i < length_bits; ++i) {
    const std::uint32_t bit = std::uint32_t{start_bit} + i;
    const std::uint32_t value =
        (std::uint32_t{data[bit / kBitsPerByte]} >> (bit % kBitsPerByte)) & 1U;
    raw |= std::uint64_t{value} << i;
  }
  return raw;
}

}  // namespace sftc::protocol
