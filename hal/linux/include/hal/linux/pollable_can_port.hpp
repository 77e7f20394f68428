#pragma once
// A host CanPort that a process can wait on: its descriptor becomes readable when receive() has
// something. POSIX only, so it is not part of the portable CanPort the firmware app sees (the MCU
// waits on its tick).
#include "hal/can_port.hpp"

namespace sftc::hal {

class PollableCanPort : public CanPort {
 public:
  /// For poll(); -1 when the port has no descriptor (an in-memory endpoint).
  virtual int read_fd() const = 0;
};

}  // namespace sftc::hal
