#pragma once
// A host CanPort that a process can wait on: its descriptor becomes readable when input arrives
// (what receive() will take, or reject and count), except for input the port has already taken
// from it (holds_received()). POSIX only, so it is not part of the portable CanPort the firmware
// app sees (the MCU waits on its tick).
#include <poll.h>

#include "hal/can_port.hpp"

namespace sftc::hal {

class PollableCanPort : public CanPort {
 public:
  /// For poll(); -1 when the port has no descriptor (an in-memory endpoint).
  virtual int read_fd() const = 0;
  /// Input already taken from the descriptor (a batch of datagrams) that receive() has not yet
  /// handed out or rejected: read_fd() does not announce it, so a caller that stops receiving
  /// before kEmpty asks this before it waits.
  virtual bool holds_received() const { return false; }
  /// True when receive() has input to look at now (a frame, or a datagram it will reject and
  /// count, as a readable descriptor means): a non-blocking look. A port that takes datagrams in
  /// batches takes the batch right there, so its look is the receive's system call rather than
  /// one more.
  virtual bool receive_ready() {
    if (holds_received()) return true;
    pollfd waiting{read_fd(), POLLIN, 0};
    return poll(&waiting, 1, 0) > 0;
  }
};

}  // namespace sftc::hal
