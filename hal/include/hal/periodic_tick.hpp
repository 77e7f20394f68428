#pragma once
// The fixed-rate loop's pacing. Deadlines are absolute (start + k * period), so the loop does
// not drift with its own execution time, and an overrun is reported rather than hidden.
#include <cstdint>

namespace sftc::hal {

class PeriodicTick {
 public:
  virtual ~PeriodicTick() = default;
  /// Blocks until the next deadline. Returns how many deadlines had already passed without a
  /// wait_next() call (0 in a loop that keeps up); those are skipped, not caught up with.
  virtual std::uint32_t wait_next() = 0;
};

}  // namespace sftc::hal
