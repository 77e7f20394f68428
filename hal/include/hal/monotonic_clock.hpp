#pragma once
// The clock the firmware app loop reads (the control core itself never reads a clock: time is
// passed in to Controller::step). Implementations per platform come with the SIL/ECU ports.
#include <cstdint>

namespace sftc::hal {

class MonotonicClock {
 public:
  virtual ~MonotonicClock() = default;
  /// Microseconds since an arbitrary start; never goes backwards.
  virtual std::uint64_t now_us() const = 0;
};

}  // namespace sftc::hal
