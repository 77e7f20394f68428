#include "hal/linux/linux_periodic_tick.hpp"

#include "hal/linux/realtime.hpp"

namespace sftc::hal {

LinuxPeriodicTick::LinuxPeriodicTick(std::uint32_t period_us)
    : period_ns_(static_cast<std::uint64_t>(period_us) * 1000ULL),
      next_deadline_ns_(rt::monotonic_ns() + period_ns_) {}

std::uint32_t LinuxPeriodicTick::wait_next() {
  rt::sleep_until_ns(next_deadline_ns_);
  const std::uint64_t now_ns = rt::monotonic_ns();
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
