#include "protocol/e2e.hpp"

#include <array>

#include "protocol/bit_packing.hpp"
#include "protocol/crc8_j1850.hpp"

namespace sftc::protocol {
namespace {

constexpr std::uint32_t kByteMask = 0xFFU;
constexpr std::uint32_t kBitsPerByte = 8U;
constexpr std::uint8_t kCounterMask = kE2eCounterModulo - 1U;

}  // namespace

std::uint8_t e2e_crc(std::uint16_t data_id, const std::uint8_t* payload, std::size_t size_bytes) {
  const std::array<std::uint8_t, 2> id_bytes{
      static_cast<std::uint8_t>(data_id & kByteMask),
      static_cast<std::uint8_t>((std::uint32_t{data_id} >> kBitsPerByte) & kByteMask)};
  std::uint8_t reg = crc8_j1850_update(kCrc8J1850Init, id_bytes.data(), id_bytes.size());
  if (payload != nullptr && size_bytes > kE2eCrcByte + 1U) {
    reg = crc8_j1850_update(reg, payload + kE2eCrcByte + 1U, size_bytes - kE2eCrcByte - 1U);
  }
  return static_cast<std::uint8_t>(reg ^ kCrc8J1850XorOut);
}

bool e2e_protect(std::uint16_t data_id, std::uint8_t alive, std::uint8_t* payload,
                 std::size_t size_bytes) {
  if (payload == nullptr || size_bytes < kE2eMinFrameBytes) return false;
  pack_le(payload, size_bytes, kE2eCounterStartBit, kE2eCounterLengthBits, alive & kCounterMask);
  payload[kE2eCrcByte] = e2e_crc(data_id, payload, size_bytes);
  return true;
}

bool e2e_crc_matches(std::uint16_t data_id, const std::uint8_t* payload, std::size_t size_bytes) {
  if (payload == nullptr || size_bytes < kE2eMinFrameBytes) return false;
  return payload[kE2eCrcByte] == e2e_crc(data_id, payload, size_bytes);
}

std::uint8_t e2e_alive_counter(const std::uint8_t* payload, std::size_t size_bytes) {
  return static_cast<std::uint8_t>(
      unpack_le(payload, size_bytes, kE2eCounterStartBit, kE2eCounterLengthBits));
}

E2eStatus E2eChecker::check(const std::uint8_t* payload, std::size_t size_bytes) {
  if (payload == nullptr || size_bytes != config_.length_bytes || size_bytes < kE2eMinFrameBytes) {
    return E2eStatus::kBadLength;
  }
  if (!e2e_crc_matches(config_.data_id, payload, size_bytes)) return E2eStatus::kBadCrc;
  const std::uint8_t counter = e2e_alive_counter(payload, size_bytes);
  if (!has_last_counter_) {
    has_last_counter_ = true;
    last_counter_ = counter;
    return E2eStatus::kInitial;
  }
  const auto delta = static_cast<std::uint8_t>((counter - last_counter_) & kCounterMask);
  if (delta == 0U) return E2eStatus::kRepeated;
  last_counter_ = counter;
  if (delta == 1U) return E2eStatus::kOk;
  return delta <= config_.max_delta_counter ? E2eStatus::kOkSomeLost : E2eStatus::kWrongSequence;
}

}  // namespace sftc::protocol
