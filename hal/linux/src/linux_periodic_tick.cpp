#include "hal/linux/linux_periodic_tick.hpp"

#include <cerrno>

#include "monotonic_ns.hpp"

namespace sftc::hal {

LinuxPeriodicTick::LinuxPeriodicTick(std::uint32_t period_us)
    : period_ns_(static_cast<std::uint64_t>(period_us) * 1000ULL),
      next_deadline_ns_(detail::clock_ns(CLOCK_MONOTONIC) + period_ns_) {}

std::uint32_t LinuxPeriodicTick::wait_next() {
  const timespec deadline = detail::to_timespec(next_deadline_ns_);
  // A signal interrupts the sleep but not the schedule: sleep again to the same absolute time.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
  const std::uint64_t now_ns = detail::clock_ns(CLOCK_MONOTONIC);
  next_deadline_ns_ += period_ns_;
  std::uint32_t missed = 0;
  // Overrun: skip the deadlines already gone rather than firing a burst of late cycles.
  while (next_deadline_ns_ <= now_ns) {
    next_deadline_ns_ += period_ns_;
    ++missed;
  }
  return missed;
}

}  // namespace sftc::hal
