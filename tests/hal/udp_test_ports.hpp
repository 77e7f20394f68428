#pragma once
// UDP test helpers. ctest runs test cases in parallel processes, so each test finds a port range
// nobody holds (probing from a per-process start) instead of sharing a constant one.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>

#include "hal/can_port.hpp"
#include "hal/linux/udp_can_port.hpp"

namespace sftc::hal::test {

inline bool udp_port_is_free(std::uint16_t port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  local.sin_port = htons(port);
  const bool free = bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) == 0;
  close(fd);
  return free;
}

/// A base port whose whole default range is unbound right now.
inline std::uint16_t free_udp_base_port() {
  constexpr std::uint32_t kFirst = 30000;
  constexpr std::uint32_t kSlots = 3000;
  const std::uint32_t start = static_cast<std::uint32_t>(getpid()) % kSlots;
  for (std::uint32_t k = 0; k < kSlots; ++k) {
    const auto base = static_cast<std::uint16_t>(kFirst + ((start + k) % kSlots) *
                                                              UdpCanPort::kDefaultEndpointCount);
    bool all_free = true;
    for (std::uint16_t i = 0; i < UdpCanPort::kDefaultEndpointCount && all_free; ++i) {
      all_free = udp_port_is_free(static_cast<std::uint16_t>(base + i));
    }
    if (all_free) return base;
  }
  return 0;
}

/// receive() after waiting up to timeout_ms for the port's descriptor to become readable.
inline ErrorCode receive_within(PollableCanPort& port, CanFrame& frame, int timeout_ms) {
  pollfd waiting{port.read_fd(), POLLIN, 0};
  poll(&waiting, 1, timeout_ms);
  return port.receive(frame);
}

}  // namespace sftc::hal::test
