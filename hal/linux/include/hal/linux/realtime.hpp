#pragma once
// The host's real-time helpers, once: the monotonic clock, sleeping to an absolute deadline and
// spinning the rest, SCHED_FIFO with locked memory, waiting for a descriptor, and the timing
// statistics the real-time loops report. Used by the bus processes, replay's playback and the
// periodic tick.
#include <csignal>
#include <cstdint>
#include <ctime>
#include <string>
#include <vector>

#include "hal/linux/pollable_can_port.hpp"

namespace sftc::hal::rt {

/// A Linux clock [ns].
std::uint64_t clock_ns(clockid_t clock);
/// CLOCK_MONOTONIC [ns].
inline std::uint64_t monotonic_ns() {
  return clock_ns(CLOCK_MONOTONIC);
}
timespec to_timespec(std::uint64_t ns);

/// Sleeps on an absolute CLOCK_MONOTONIC deadline (clock_nanosleep TIMER_ABSTIME, so neither
/// execution time nor sleep latency accumulates), waking `spin_ns` early to spin the rest: a
/// halted virtual CPU wakes from a timer hundreds of microseconds late, a spinning one does not.
/// Returns early (false) when `stop` is given and becomes non-zero.
bool sleep_until_ns(std::uint64_t deadline_ns, std::uint64_t spin_ns = 0,
                    const volatile std::sig_atomic_t* stop = nullptr);

/// Locks memory and switches to SCHED_FIFO at `priority`, with no timer slack; says once on
/// stderr (prefixed by `who`) what was not permitted and carries on. True when both took effect.
bool enter_realtime(const char* who, int priority);

/// Waits until `fd` is readable or the absolute deadline passes (ppoll, to the nanosecond);
/// false at the deadline, or early when `stop` is given and becomes non-zero.
bool wait_readable_until_ns(int fd, std::uint64_t until_ns,
                            const volatile std::sig_atomic_t* stop = nullptr);
/// Until `port` has input for receive(), spinning the first 500 us on its non-blocking
/// receive_ready() (a lockstep peer's answer usually comes within microseconds and a blocking
/// poll costs a scheduler round trip; on the udp port the look that finds it has taken it), then
/// blocking on its descriptor. The spin yields the core between looks, so a peer waiting for it
/// on the same core runs at once. The deadline is absolute, so datagrams that are not the answer
/// cannot keep extending the wait.
bool wait_receivable_spin_until_ns(PollableCanPort& port, std::uint64_t until_ns,
                                   const volatile std::sig_atomic_t* stop = nullptr);

/// Timing samples [us] in a fixed-resolution histogram, so memory stays flat however long a run
/// is: percentiles are bin upper edges (capped by the exact maximum); samples beyond the range
/// fall in the last bin.
class TimingStats {
 public:
  explicit TimingStats(double resolution_us = 0.1, double range_us = 10000.0);
  void add(double us);  ///< negative samples count as their magnitude
  std::uint64_t count() const { return count_; }
  double percentile(double p) const;  ///< p in [0, 100]; 0 when empty
  double max() const { return max_us_; }
  double resolution_us() const { return resolution_us_; }
  /// "n=… p50=… p99=… max=… us"
  std::string summary() const;
  /// {"n": …, "p50": …, "p99": …, "max": …} (us), for the timing reports.
  std::string json() const;

 private:
  double resolution_us_;
  std::vector<std::uint32_t> bins_;
  std::uint64_t count_ = 0;
  double max_us_ = 0.0;
};

}  // namespace sftc::hal::rt
