#pragma once
// Faults injected on the bus between plant and ECU (sftc-can-proxy, `sftc-sil run --inject`):
// each rule hits the frames of one message whose per-message index n (0, 1, ... as they pass)
// lies in [first, last]. What the ECU's (or plant's) receive checks must catch:
//   drop    the frame is not forwarded (missing / deadline miss)
//   crc     one payload bit flipped, CRC left stale (corruption)
//   repeat  the previous frame of that message sent again instead (repeated alive counter)
//   jump    alive counter +5, CRC recomputed (lost frames / wrong sequence)
//   range   SENSORS pressure_fr or VALVE_CMD spool_fr set past its DBC range, CRC valid
//   delay   held back and sent after the next frame of that message (late, out of order)
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hal/can_frame.hpp"

namespace sftc::sil {

enum class FaultKind : std::uint8_t { kDrop, kCrc, kRepeat, kJump, kRange, kDelay };

struct FaultRule {
  FaultKind kind = FaultKind::kDrop;
  std::uint32_t can_id = 0;
  std::uint64_t first = 0, last = 0;  ///< per-message frame indices, inclusive
};

/// "KIND:MESSAGE@FIRST[-LAST]", MESSAGE a DBC name (SENSORS, SYNC, VALVE_CMD, ECU_STATUS) or
/// a short name (sensors, sync, command, status); LAST may be "end". nullopt + why on error.
std::optional<FaultRule> parse_fault_rule(const std::string& text, std::string& error);

class FaultInjector {
 public:
  explicit FaultInjector(std::vector<FaultRule> rules);
  /// One frame in; the frames to forward, in order, appended to `out` (none, one, or a
  /// delayed frame after this one).
  void process(const hal::CanFrame& in, std::vector<hal::CanFrame>& out);
  std::uint64_t injected() const { return injected_; }

 private:
  struct Stream {
    std::uint32_t can_id = 0;
    std::uint64_t count = 0;
    hal::CanFrame previous{};
    bool has_previous = false;
    hal::CanFrame delayed{};
    bool has_delayed = false;
  };
  Stream& stream(std::uint32_t can_id);

  std::vector<FaultRule> rules_;
  std::vector<Stream> streams_;
  std::uint64_t injected_ = 0;
};

}  // namespace sftc::sil
