#include "hal/linux/linux_monotonic_clock.hpp"

#include "hal/linux/realtime.hpp"

namespace sftc::hal {

std::uint64_t LinuxMonotonicClock::now_us() const {
  return rt::monotonic_ns() / 1000ULL;
}

}  // namespace sftc::hal
