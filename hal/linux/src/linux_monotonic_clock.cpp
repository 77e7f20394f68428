#include "hal/linux/linux_monotonic_clock.hpp"

#include "monotonic_ns.hpp"

namespace sftc::hal {

std::uint64_t LinuxMonotonicClock::now_us() const {
  return detail::clock_ns(CLOCK_MONOTONIC) / 1000ULL;
}

}  // namespace sftc::hal
