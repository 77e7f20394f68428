#pragma once
// The one bus argument every process takes, and the port it opens:
//   --bus vcan0       any SocketCAN interface name (also can0, vcan1, ...)
//   --bus udp:PORT    the CAN-over-loopback transport on ports [PORT, PORT + 8) of 127.0.0.1
//   --bus inproc      the in-memory bus (plant and firmware in one process)
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "hal/linux/pollable_can_port.hpp"

namespace sftc::hal {

class InMemoryBus;

enum class BusKind : std::uint8_t { kSocketCan, kUdpLoopback, kInProcess };

struct BusArgument {
  BusKind kind = BusKind::kInProcess;
  std::string interface_name;       ///< kSocketCan only
  std::uint16_t udp_base_port = 0;  ///< kUdpLoopback only
};

/// nullopt and a message naming the accepted forms when text is none of them.
std::optional<BusArgument> parse_bus_argument(std::string_view text, std::string& error);

struct BusPortOptions {
  bool receive_own_messages = false;
  InMemoryBus* in_process_bus = nullptr;  ///< required for kInProcess; the bus outlives the port
  std::uint32_t session = 0;              ///< udp: the run's session id (udp_can_port.hpp); 0 none
  /// udp: send only to the ports bound at the last look (udp_can_port.hpp); the lockstep nodes.
  bool udp_bound_ports_only = false;
  /// udp: frames of a burst carry their send time (UdpCanPort::Config::stamp_send_time); the
  /// bus recorder, which orders the bus by it.
  bool udp_stamp_send_time = false;
};

/// Opens a port on the bus; nullptr and the reason in error on failure.
std::unique_ptr<PollableCanPort> open_bus_port(const BusArgument& bus,
                                               const BusPortOptions& options, std::string& error);

}  // namespace sftc::hal
