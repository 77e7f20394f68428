// sftc-can-proxy: forwards every frame between the plant's bus and the ECU's bus, injecting the
// faults it is given (bus/fault_injection.hpp). Works on any pair of buses the --bus
// argument names (udp:PORT ranges or SocketCAN interfaces), so one set of degradation tests
// serves both transports.
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <iostream>
#include <optional>

#include "bus/fault_injection.hpp"
#include "guarded_main.hpp"
#include "hal/linux/bus_factory.hpp"
#include "hal/linux/udp_can_port.hpp"
#include "node_options.hpp"
#include "readiness.hpp"

using namespace sftc;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*signal*/) {
  g_stop = 1;
}
constexpr int kIdleTimeout_ms = 10000;
constexpr auto kSpin = std::chrono::microseconds(500);

constexpr int kMaxFramesPerPump = 256;  // then look at the other side (and the stop flag)

std::optional<hal::BusArgument> parse(const std::string& text, const char* option) {
  std::string error;
  auto bus = hal::parse_bus_argument(text, error);
  if (!bus || bus->kind == hal::BusKind::kInProcess) {
    std::cerr << "sftc-can-proxy: " << option << " " << text << ": "
              << (bus ? "inproc has no other process" : error) << "\n";
    return std::nullopt;
  }
  return bus;
}

/// The two sides share frames: the same interface, or overlapping udp ranges.
bool same_bus(const hal::BusArgument& a, const hal::BusArgument& b) {
  if (a.kind != b.kind) return false;
  if (a.kind == hal::BusKind::kSocketCan) return a.interface_name == b.interface_name;
  const int d = static_cast<int>(a.udp_base_port) - static_cast<int>(b.udp_base_port);
  return d > -static_cast<int>(hal::UdpCanPort::kDefaultEndpointCount) &&
         d < static_cast<int>(hal::UdpCanPort::kDefaultEndpointCount);
}

std::unique_ptr<hal::PollableCanPort> open(const hal::BusArgument& bus, const std::string& text,
                                           const char* option, std::uint32_t session) {
  std::string error;
  hal::BusPortOptions options;
  options.session = session;
  auto port = hal::open_bus_port(bus, options, error);
  if (!port) std::cerr << "sftc-can-proxy: " << option << " " << text << ": " << error << "\n";
  return port;
}
int run(int argc, char** argv) {
  CLI::App app{
      "sftc-can-proxy: forwards frames between the plant's bus and the ECU's, injecting faults"};
  std::string plant_bus, ecu_bus;
  std::vector<std::string> rules_text;
  app.add_option("--plant-bus", plant_bus, "the plant's side: udp:PORT or a SocketCAN interface")
      ->required();
  app.add_option("--ecu-bus", ecu_bus, "the ECU's side: udp:PORT or a SocketCAN interface")
      ->required();
  app.add_option(
      "--inject", rules_text,
      "KIND:MESSAGE@FIRST[-LAST], repeatable; KIND drop|crc|repeat|jump|range|delay, MESSAGE "
      "sensors|sync|command|status, FIRST/LAST per-message frame indices (LAST may be end)");
  std::uint32_t session = 0;
  app.add_option("--session", session,
                 "udp: the run's session id on both sides (sftc-sil run picks one; 0 untagged)");
  int ready_fd = -1;
  sil::add_ready_option(app, ready_fd);
  int verdict_fd = -1;
  app.add_option("--verdict-fd", verdict_fd,
                 "write the exit status's verdict ('0' every frame forwarded, '1' not) to this "
                 "inherited descriptor before exiting (the harness's, which need not wait for the "
                 "exit itself; -1: none)");
  app.footer(
      "The two sides must be different buses (udp ranges PORT..PORT+3 that do not overlap). Exit "
      "status: 0 stopped by SIGINT/SIGTERM or idle (10 s), 1 some frame could not be forwarded, 2 "
      "usage or bus error.");
  SFTC_NODE_PARSE(app, argc, argv);
  std::vector<sil::FaultRule> rules;
  for (const auto& t : rules_text) {
    std::string error;
    const auto r = sil::parse_fault_rule(t, error);
    if (!r) {
      std::cerr << "sftc-can-proxy: --inject " << error << "\n";
      return 2;
    }
    rules.push_back(*r);
  }
  const auto plant_arg = parse(plant_bus, "--plant-bus");
  const auto ecu_arg = parse(ecu_bus, "--ecu-bus");
  if (!plant_arg || !ecu_arg) return 2;
  if (same_bus(*plant_arg, *ecu_arg)) {
    std::cerr << "sftc-can-proxy: --plant-bus " << plant_bus << " and --ecu-bus " << ecu_bus
              << " are the same bus: the proxy would forward its own frames forever\n";
    return 2;
  }
  auto plant = open(*plant_arg, plant_bus, "--plant-bus", session);
  auto ecu = open(*ecu_arg, ecu_bus, "--ecu-bus", session);
  if (!plant || !ecu) return 2;
  sil::signal_ready(ready_fd);  // both sides bound: no frame of the run passes us by
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  sil::FaultInjector injector(std::move(rules));
  std::vector<hal::CanFrame> out;
  std::uint64_t forwarded = 0, send_failures = 0;
  const auto pump = [&](hal::CanPort& from, hal::CanPort& to) {
    bool any = false;
    hal::CanFrame f;
    for (int n = 0; n < kMaxFramesPerPump && g_stop == 0 && from.receive(f) == hal::ErrorCode::kOk;
         ++n) {
      any = true;
      out.clear();
      injector.process(f, out);
      for (const auto& o : out) {
        if (to.send(o) == hal::ErrorCode::kOk)
          ++forwarded;
        else
          ++send_failures;
      }
    }
    return any;
  };
  pollfd fds[2] = {{plant->read_fd(), POLLIN, 0}, {ecu->read_fd(), POLLIN, 0}};
  auto idle_since = std::chrono::steady_clock::now();
  while (g_stop == 0) {
    // Both directions every pass (no short-circuit): neither side may starve the other.
    const bool to_ecu = pump(*plant, *ecu);
    const bool to_plant = pump(*ecu, *plant);
    const bool moved = to_ecu || to_plant;
    const auto now = std::chrono::steady_clock::now();
    if (moved) {
      idle_since = now;
      continue;
    }
    if (now - idle_since < kSpin) continue;  // lockstep answers come within microseconds
    if (poll(fds, 2, kIdleTimeout_ms) == 0) break;
    idle_since = std::chrono::steady_clock::now();
  }
  std::cerr << "sftc-can-proxy: " << forwarded << " frames forwarded, " << injector.injected()
            << " faults injected, " << send_failures << " send failures\n";
  const int status = send_failures == 0 ? 0 : 1;
  if (verdict_fd >= 0) {
    const char byte = status == 0 ? '0' : '1';
    while (write(verdict_fd, &byte, 1) < 0 && errno == EINTR) {
    }
    close(verdict_fd);
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  return sftc::sil::guarded_main("sftc-can-proxy", run, argc, argv);
}
