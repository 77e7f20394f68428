#pragma once
// A clock the test sets by hand, so timestamps are exact expected values.
#include "hal/monotonic_clock.hpp"

namespace sftc::hal::test {

class FakeClock final : public MonotonicClock {
 public:
  std::uint64_t now_us() const override { return now_us_; }
  void set_us(std::uint64_t now_us) { now_us_ = now_us; }

 private:
  std::uint64_t now_us_ = 0;
};

}  // namespace sftc::hal::test
