#pragma once
// CanPort on a SocketCAN interface (vcan0, can0, ...): CAN_RAW with CAN FD frames, non-blocking.
// The kernel's loopback stays on (CAN_RAW_LOOPBACK), so other sockets on this host see our frames
// as other nodes on the bus would; our own frames come back only with receive_own_messages.
// Error frames (controller warning/passive, bus-off, restarted) drive state(); receive
// timestamps are the kernel's (SO_TIMESTAMP) mapped onto CLOCK_MONOTONIC.
#include <cstdint>
#include <string>

#include "hal/linux/pollable_can_port.hpp"

namespace sftc::hal {

class SocketCanPort final : public PollableCanPort {
 public:
  struct Config {
    std::string interface_name;
    bool receive_own_messages = false;
  };

  SocketCanPort() = default;
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  /// kUnsupported when the kernel has no AF_CAN (EAFNOSUPPORT); kInvalidArgument for an unknown
  /// interface or one that is down (writes would fail with ENETDOWN); the reason in error.
  ErrorCode open(const Config& config, std::string& error);
  /// True when the interface's MTU admits FD frames (CANFD_MTU); FD sends fail otherwise.
  bool fd_capable() const { return fd_capable_; }

  ErrorCode send(const CanFrame& frame) override;
  ErrorCode receive(CanFrame& frame) override;
  BusState state() const override { return state_; }
  const CanCounters& counters() const override { return counters_; }
  int read_fd() const override { return fd_; }

 private:
  int fd_ = -1;
  bool fd_capable_ = false;
  BusState state_ = BusState::kErrorActive;
  std::uint32_t kernel_drops_seen_ = 0;
  CanCounters counters_;
};

}  // namespace sftc::hal
