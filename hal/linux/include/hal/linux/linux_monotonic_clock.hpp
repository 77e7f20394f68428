#pragma once
// MonotonicClock on CLOCK_MONOTONIC: the clock the periodic tick sleeps on, so loop timing and
// frame timestamps share one time base.
#include "hal/monotonic_clock.hpp"

namespace sftc::hal {

class LinuxMonotonicClock final : public MonotonicClock {
 public:
  std::uint64_t now_us() const override;
};

}  // namespace sftc::hal
