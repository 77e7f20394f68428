#pragma once
// A host CanPort that a process can wait on: its descriptor becomes readable when receive() has
// something. POSIX only, so it is not part of the portable CanPort the firmware app sees (the MCU
// waits on its tick).
#include <poll.h>

#include "hal/can_port.hpp"

namespace sftc::hal {

class PollableCanPort : public CanPort {
 public:
  /// For poll(); -1 when the port has no descriptor (an in-memory endpoint).
  virtual int read_fd() const = 0;
  /// Frames already taken from the descriptor (a batch) and not yet handed out by receive():
  /// read_fd() does not announce them, so a caller that stops receiving before kEmpty asks this
  /// before it waits.
  virtual bool holds_received() const { return false; }
  /// True when receive() has a frame now: a non-blocking look at the descriptor; a port that
  /// takes datagrams in batches takes the batch right there, so the look is the receive's system
  /// call rather than one more.
  virtual bool receive_ready() {
    if (holds_received()) return true;
    pollfd waiting{read_fd(), POLLIN, 0};
    return poll(&waiting, 1, 0) > 0;
  }
};

}  // namespace sftc::hal
