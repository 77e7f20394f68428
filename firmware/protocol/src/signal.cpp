#include "protocol/signal.hpp"

#include <cmath>

#include "protocol/bit_packing.hpp"

namespace sftc::protocol {
namespace {

/// Relative tolerance for "min/scale is an integer": covers decimal scales such as 1e-6 that
/// binary floating point cannot hold exactly.
constexpr double kIntegerTolerance = 1e-9;

std::int64_t raw_bound(const SignalDescriptor& signal, double physical, bool upper) {
  const double x = (physical - signal.offset) / signal.scale;
  const double nearest = std::round(x);
  if (std::fabs(x - nearest) <= kIntegerTolerance * (1.0 + std::fabs(x))) {
    return static_cast<std::int64_t>(nearest);
  }
  return static_cast<std::int64_t>(upper ? std::floor(x) : std::ceil(x));
}

}  // namespace

std::int64_t raw_min(const SignalDescriptor& signal) {
  return raw_bound(signal, signal.min, false);
}

std::int64_t raw_max(const SignalDescriptor& signal) {
  return raw_bound(signal, signal.max, true);
}

std::int64_t to_raw(const SignalDescriptor& signal, float value, bool& in_range) {
  const std::int64_t lowest = raw_min(signal);
  const std::int64_t highest = raw_max(signal);
  if (!std::isfinite(value)) {
    in_range = false;
    return lowest;
  }
  const auto min_value = static_cast<float>(signal.min);
  const auto max_value = static_cast<float>(signal.max);
  in_range = value >= min_value && value <= max_value;
  const float steps =
      (value - static_cast<float>(signal.offset)) / static_cast<float>(signal.scale);
  const auto raw = static_cast<std::int64_t>(std::llround(steps));
  if (raw < lowest) return lowest;
  if (raw > highest) return highest;
  return raw;
}

float to_physical(const SignalDescriptor& signal, std::int64_t raw, bool& in_range) {
  in_range = raw >= raw_min(signal) && raw <= raw_max(signal);
  return static_cast<float>(raw) * static_cast<float>(signal.scale) +
         static_cast<float>(signal.offset);
}

bool write_raw(const SignalDescriptor& signal, std::int64_t raw, std::uint8_t* payload,
               std::size_t size_bytes) {
  if (signal.byte_order != ByteOrder::kLittleEndian) return false;
  return pack_le(payload, size_bytes, signal.start_bit, signal.length_bits,
                 static_cast<std::uint64_t>(raw));
}

std::int64_t read_raw(const SignalDescriptor& signal, const std::uint8_t* payload,
                      std::size_t size_bytes) {
  if (signal.byte_order != ByteOrder::kLittleEndian) return 0;
  const std::uint64_t raw = unpack_le(payload, size_bytes, signal.start_bit, signal.length_bits);
  return signal.is_signed ? sign_extend(raw, signal.length_bits) : static_cast<std::int64_t>(raw);
}

}  // namespace sftc::protocol
