#pragma once
// PeriodicTick on clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME): absolute deadlines
// start + k * period, so neither execution time nor sleep latency accumulates as drift.
#include <cstdint>
#include <ctime>

#include "hal/periodic_tick.hpp"

namespace sftc::hal {

class LinuxPeriodicTick final : public PeriodicTick {
 public:
  /// The first deadline is one period after construction. period_us must be > 0.
  explicit LinuxPeriodicTick(std::uint32_t period_us);
  std::uint32_t wait_next() override;

 private:
  std::uint64_t period_ns_;
  std::uint64_t next_deadline_ns_;
};

}  // namespace sftc::hal
