#pragma once
// A DBC signal as data: where it sits in the payload and how raw maps to physical
// (physical = raw · scale + offset, valid within [min, max]). One constexpr table per frame in
// protocol/suspension_dbc.hpp mirrors sil/protocol/suspension.dbc; tests/firmware/protocol compares
// them.
#include <cstddef>
#include <cstdint>

namespace sftc::protocol {

enum class ByteOrder : std::uint8_t {
  kLittleEndian,  ///< Intel, DBC "@1" (the only order this protocol uses)
  kBigEndian,     ///< Motorola, DBC "@0"
};

struct SignalDescriptor {
  const char* name;          ///< DBC signal name
  std::uint16_t start_bit;   ///< DBC start bit (LSB for @1)
  std::uint8_t length_bits;  ///< field width [bit]
  ByteOrder byte_order;      ///< DBC @1 / @0
  bool is_signed;            ///< DBC "-" (two's complement raw)
  double scale;              ///< physical units per raw step (the resolution)
  double offset;             ///< physical value of raw 0
  double min;                ///< smallest valid physical value
  double max;                ///< largest valid physical value
  const char* unit;          ///< DBC unit string (SI)
};

/// Smallest raw value whose physical value is ≥ min (round-off of min/scale tolerated).
std::int64_t raw_min(const SignalDescriptor& signal);
/// Largest raw value whose physical value is ≤ max.
std::int64_t raw_max(const SignalDescriptor& signal);

/// Raw value of a physical one: round((value − offset)/scale), clamped to [raw_min, raw_max].
/// `in_range` is false if value is outside [min, max] or not finite (NaN encodes as raw_min).
std::int64_t to_raw(const SignalDescriptor& signal, float value, bool& in_range);

/// Physical value of a raw one; `in_range` is false outside [raw_min, raw_max].
float to_physical(const SignalDescriptor& signal, std::int64_t raw, bool& in_range);

/// Writes `raw` (two's complement if signed) into the payload; false if it does not fit.
bool write_raw(const SignalDescriptor& signal, std::int64_t raw, std::uint8_t* payload,
               std::size_t size_bytes);
/// Reads the raw value (sign-extended if signed) from the payload.
std::int64_t read_raw(const SignalDescriptor& signal, const std::uint8_t* payload,
                      std::size_t size_bytes);

}  // namespace sftc::protocol
