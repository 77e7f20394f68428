#pragma once
// A clock that reads what it was last set to: the simulated time of a lockstep run, so that
// frames on the in-memory bus carry the plant's time, not the wall's.
#include <cstdint>

#include "hal/monotonic_clock.hpp"

namespace sftc::hal {

class SteppedClock final : public MonotonicClock {
 public:
  std::uint64_t now_us() const override { return now_us_; }
  void set(std::uint64_t t_us) { now_us_ = t_us; }

 private:
  std::uint64_t now_us_ = 0;
};

}  // namespace sftc::hal
