#include "hal/linux/realtime.hpp"

#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>

namespace sftc::hal::rt {

std::uint64_t clock_ns(clockid_t clock) {
  timespec now{};
  clock_gettime(clock, &now);
  return static_cast<std::uint64_t>(now.tv_sec) * 1000000000ULL +
         static_cast<std::uint64_t>(now.tv_nsec);
}

timespec to_timespec(std::uint64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000ULL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000ULL);
  return ts;
}

bool sleep_until_ns(std::uint64_t deadline_ns, std::uint64_t spin_ns,
                    const volatile std::sig_atomic_t* stop) {
  const auto stopped = [stop] { return stop != nullptr && *stop != 0; };
  if (deadline_ns > spin_ns) {
    const timespec wake = to_timespec(deadline_ns - spin_ns);
    // A signal interrupts the sleep but not the schedule: sleep again to the same absolute time.
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
      if (stopped()) return false;
    }
  }
  while (monotonic_ns() < deadline_ns) {
    if (stopped()) return false;
  }
  return true;
}

bool enter_realtime(const char* who, int priority) {
  std::string refused;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    refused += std::string(" mlockall: ") + std::strerror(errno) + ";";
  }
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    refused += std::string(" SCHED_FIFO: ") + std::strerror(errno) + ";";
  }
  prctl(PR_SET_TIMERSLACK, 1UL);  // 1 ns: no 50 us default slack on our deadlines
  if (refused.empty()) return true;
  std::cerr << who << ": real-time not fully permitted (" << refused.substr(1)
            << " carrying on without it)\n";
  return false;
}

bool wait_readable_until_ns(int fd, std::uint64_t until_ns,
                            const volatile std::sig_atomic_t* stop) {
  for (;;) {
    const std::uint64_t now = monotonic_ns();
    if (now >= until_ns || (stop != nullptr && *stop != 0)) return false;
    pollfd pfd{fd, POLLIN, 0};
    // poll's resolution is 1 ms; ppoll takes the remaining time to the nanosecond.
    const timespec left = to_timespec(until_ns - now);
    const int r = ppoll(&pfd, 1, &left, nullptr);
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) return false;
  }
}

bool wait_receivable_spin_until_ns(PollableCanPort& port, std::uint64_t until_ns,
                                   const volatile std::sig_atomic_t* stop) {
  constexpr std::uint64_t kSpin_ns = 500000;
  const std::uint64_t spin_end = std::min(until_ns, monotonic_ns() + kSpin_ns);
  do {
    if (port.receive_ready()) return true;
    if (stop != nullptr && *stop != 0) return false;
    // Hand the core to whoever is runnable on it: with fewer free cores than spinning peers
    // (the lockstep pair, the recorder, a loaded machine) the answer we spin for comes from a
    // process this spin would otherwise keep off the core; alone on it, yield returns at once.
    sched_yield();
  } while (monotonic_ns() < spin_end);
  return port.receive_ready() || wait_readable_until_ns(port.read_fd(), until_ns, stop);
}

TimingStats::TimingStats(double resolution_us, double range_us)
    : resolution_us_(resolution_us),
      bins_(static_cast<std::size_t>(std::ceil(range_us / resolution_us)) + 1U, 0U) {}

void TimingStats::add(double us) {
  const double v = std::fabs(us);
  const double bin = std::floor(v / resolution_us_);
  const std::size_t last = bins_.size() - 1U;
  const std::size_t i = bin < static_cast<double>(last) ? static_cast<std::size_t>(bin) : last;
  if (bins_[i] < 0xFFFFFFFFU) ++bins_[i];
  ++count_;
  max_us_ = std::max(max_us_, v);
}

double TimingStats::percentile(double p) const {
  if (count_ == 0) return 0.0;
  const auto need = static_cast<std::uint64_t>(std::ceil(p / 100.0 * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= need && seen > 0) {
      if (i + 1U == bins_.size()) return max_us_;  // the overflow bin: only the maximum is known
      return std::min(static_cast<double>(i + 1U) * resolution_us_, max_us_);
    }
  }
  return max_us_;
}

std::string TimingStats::summary() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "n=%llu p50=%.1f p99=%.1f max=%.1f us",
                static_cast<unsigned long long>(count_), percentile(50), percentile(99), max());
  return buf;
}

std::string TimingStats::json() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "{\"n\": %llu, \"p50\": %.3f, \"p99\": %.3f, \"max\": %.3f}",
                static_cast<unsigned long long>(count_), percentile(50), percentile(99), max());
  return buf;
}

}  // namespace sftc::hal::rt
