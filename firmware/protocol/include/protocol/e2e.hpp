#pragma once
// End-to-end protection in the style of AUTOSAR E2E profile 1, the layout every frame of
// sil/protocol/suspension.dbc uses: byte 0 = CRC-8 SAE J1850 over the frame's 16-bit data ID
// (low byte, then high byte) followed by payload bytes 1..n-1; bits 8..11 (low nibble of byte 1)
// = 4-bit alive counter, +1 per transmission, wrapping 15 -> 0. The data ID is never sent: a frame
// checked against the wrong ID fails its CRC (masquerade / wrong-id protection).
#include <cstddef>
#include <cstdint>

namespace sftc::protocol {

constexpr std::size_t kE2eCrcByte = 0U;
constexpr std::uint16_t kE2eCounterStartBit = 8U;
constexpr std::uint8_t kE2eCounterLengthBits = 4U;
constexpr std::uint8_t kE2eCounterModulo = 16U;
/// Smallest frame that holds the CRC byte and the counter nibble.
constexpr std::size_t kE2eMinFrameBytes = 2U;

/// CRC of a frame for `data_id` (byte 0 of `payload` is excluded, whatever it holds).
std::uint8_t e2e_crc(std::uint16_t data_id, const std::uint8_t* payload, std::size_t size_bytes);

/// Writes the alive counter (low 4 bits of `alive`) and then the CRC into `payload`.
/// Returns false (payload untouched) if the frame is shorter than kE2eMinFrameBytes.
bool e2e_protect(std::uint16_t data_id, std::uint8_t alive, std::uint8_t* payload,
                 std::size_t size_bytes);

/// True when byte 0 matches the CRC over `data_id` and bytes 1..n-1.
bool e2e_crc_matches(std::uint16_t data_id, const std::uint8_t* payload, std::size_t size_bytes);

/// The alive counter of a frame (0 for a frame too short to hold one).
std::uint8_t e2e_alive_counter(const std::uint8_t* payload, std::size_t size_bytes);

enum class E2eStatus : std::uint8_t {
  kOk,             ///< CRC good, counter advanced by exactly 1
  kOkSomeLost,     ///< CRC good, counter advanced by 2..max_delta_counter (frames lost)
  kInitial,        ///< CRC good, first frame since reset: no counter history to compare
  kRepeated,       ///< CRC good, same counter as the last accepted frame (stale / duplicate)
  kWrongSequence,  ///< CRC good, counter jumped by more than max_delta_counter
  kBadCrc,         ///< CRC mismatch: corrupted, or checked against the wrong data ID
  kBadLength,      ///< not the frame's length
};

/// Statuses whose data may be used: the value is new and intact.
constexpr bool e2e_accepted(E2eStatus status) {
  return status == E2eStatus::kOk || status == E2eStatus::kOkSomeLost ||
         status == E2eStatus::kInitial;
}

struct E2eConfig {
  std::uint16_t data_id = 0;           ///< the frame's E2EDataID (DBC BA_)
  std::uint8_t length_bytes = 0;       ///< expected payload length [bytes]
  std::uint8_t max_delta_counter = 1;  ///< largest accepted counter step (1 = no loss allowed)
};

/// Receiver side: CRC and alive-counter supervision of one frame stream.
class E2eChecker {
 public:
  explicit E2eChecker(const E2eConfig& config) : config_(config) {}

  /// Forgets the counter history (the next good frame is kInitial).
  void reset() { has_last_counter_ = false; }

  /// Checks one received frame. A repeated counter or a bad CRC leaves the history unchanged; a
  /// wrong sequence re-synchronises on the new counter, so one jump is reported once.
  E2eStatus check(const std::uint8_t* payload, std::size_t size_bytes);

  const E2eConfig& config() const { return config_; }

 private:
  E2eConfig config_;
  bool has_last_counter_ = false;
  std::uint8_t last_counter_ = 0;
};

}  // namespace sftc::protocol
