#include "hal/linux/bus_factory.hpp"

#include <net/if.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "hal/inmemory/in_memory_bus.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "hal/linux/udp_can_port.hpp"

namespace sftc::hal {
namespace {

constexpr std::string_view kUdpPrefix = "udp:";
constexpr std::string_view kAcceptedForms =
    "expected an interface name (e.g. vcan0), udp:PORT (e.g. udp:47000) or inproc";

// Linux interface names: < IFNAMSIZ characters, no '/', ':' or whitespace. Restricting to the
// characters real CAN interfaces use keeps typos like "udp47000:" from reaching the kernel.
bool is_interface_name(std::string_view text) {
  if (text.empty() || text.size() >= IFNAMSIZ) return false;
  return std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

// Forwards to an endpoint the in-memory bus owns, so every kind comes back as a unique_ptr.
class BorrowedPort final : public PollableCanPort {
 public:
  explicit BorrowedPort(CanPort& port) : port_(port) {}
  ErrorCode send(const CanFrame& frame) override { return port_.send(frame); }
  ErrorCode receive(CanFrame& frame) override { return port_.receive(frame); }
  BusState state() const override { return port_.state(); }
  const CanCounters& counters() const override { return port_.counters(); }
  int read_fd() const override { return -1; }

 private:
  CanPort& port_;
};

}  // namespace

std::optional<BusArgument> parse_bus_argument(std::string_view text, std::string& error) {
  BusArgument bus;
  if (text == "inproc") {
    bus.kind = BusKind::kInProcess;
    return bus;
  }
  if (text.substr(0, kUdpPrefix.size()) == kUdpPrefix) {
    const std::string_view digits = text.substr(kUdpPrefix.size());
    unsigned int port = 0;
    const auto [end, status] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
    const std::uint32_t last = port + UdpCanPort::kDefaultEndpointCount - 1U;
    if (digits.empty() || status != std::errc{} || end != digits.data() + digits.size() ||
        port == 0 || last > 65535U) {
      error = "--bus " + std::string(text) + ": PORT must be a number in 1.." +
              std::to_string(65536U - UdpCanPort::kDefaultEndpointCount) + " (the bus uses PORT.." +
              "PORT+" + std::to_string(UdpCanPort::kDefaultEndpointCount - 1U) + ")";
      return std::nullopt;
    }
    bus.kind = BusKind::kUdpLoopback;
    bus.udp_base_port = static_cast<std::uint16_t>(port);
    return bus;
  }
  if (is_interface_name(text)) {
    bus.kind = BusKind::kSocketCan;
    bus.interface_name = std::string(text);
    return bus;
  }
  error = "--bus '" + std::string(text) + "': " + std::string(kAcceptedForms);
  return std::nullopt;
}

std::unique_ptr<PollableCanPort> open_bus_port(const BusArgument& bus,
                                               const BusPortOptions& options, std::string& error) {
  switch (bus.kind) {
    case BusKind::kSocketCan: {
      auto port = std::make_unique<SocketCanPort>();
      SocketCanPort::Config config;
      config.interface_name = bus.interface_name;
      config.receive_own_messages = options.receive_own_messages;
      if (port->open(config, error) != ErrorCode::kOk) return nullptr;
      return port;
    }
    case BusKind::kUdpLoopback: {
      auto port = std::make_unique<UdpCanPort>();
      UdpCanPort::Config config;
      config.base_port = bus.udp_base_port;
      config.receive_own_messages = options.receive_own_messages;
      config.session = options.session;
      config.bound_ports_only = options.udp_bound_ports_only;
      config.stamp_send_time = options.udp_stamp_send_time;
      if (port->open(config, error) != ErrorCode::kOk) return nullptr;
      return port;
    }
    case BusKind::kInProcess: {
      if (options.in_process_bus == nullptr) {
        error = "--bus inproc: no in-memory bus in this process";
        return nullptr;
      }
      CanPort* endpoint = options.in_process_bus->attach(options.receive_own_messages);
      if (endpoint == nullptr) {
        error = "--bus inproc: all " + std::to_string(InMemoryBus::kMaxEndpoints) +
                " endpoints are taken";
        return nullptr;
      }
      return std::make_unique<BorrowedPort>(*endpoint);
    }
  }
  error = "unknown bus kind";
  return nullptr;
}

}  // namespace sftc::hal
