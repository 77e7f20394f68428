#include <catch2/catch.hpp>

#include <ctime>

#include "hal/linux/linux_monotonic_clock.hpp"
#include "hal/linux/linux_periodic_tick.hpp"

using namespace sftc::hal;

namespace {
void sleep_us(long us) {
  const timespec duration{us / 1000000, (us % 1000000) * 1000};
  nanosleep(&duration, nullptr);
}
}  // namespace

TEST_CASE("monotonic clock never goes backwards") {
  // Property: successive readings are non-decreasing.
  const LinuxMonotonicClock clock;
  std::uint64_t previous = clock.now_us();
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t now = clock.now_us();
    CHECK(now >= previous);
    previous = now;
  }
}

TEST_CASE("periodic tick does not return before its absolute deadline") {
  // Property: k calls to wait_next() take at least k periods from construction.
  constexpr std::uint32_t kPeriodUs = 2000;
  constexpr int kTicks = 5;
  const LinuxMonotonicClock clock;
  const std::uint64_t start = clock.now_us();
  LinuxPeriodicTick tick(kPeriodUs);
  for (int i = 0; i < kTicks; ++i) tick.wait_next();
  CHECK(clock.now_us() - start >= static_cast<std::uint64_t>(kTicks) * kPeriodUs);
}

TEST_CASE("periodic tick reports deadlines missed by an overrun") {
  // Property: a cycle that overruns by more than m periods makes wait_next() return >= m
  // (a loaded machine can only make the overrun longer, so this is a lower bound).
  constexpr std::uint32_t kPeriodUs = 2000;
  constexpr long kOverrunUs = 5 * kPeriodUs + kPeriodUs / 2;
  LinuxPeriodicTick tick(kPeriodUs);
  tick.wait_next();
  sleep_us(kOverrunUs);
  CHECK(tick.wait_next() >= 4);
}
