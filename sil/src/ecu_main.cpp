// sftc-ecu: the firmware ECU application behind the Linux HAL, on a CAN bus. Lockstep: one control
// cycle per SYNC frame, time taken from the SYNC step (the plant owns simulated time).
#include <poll.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "app/ecu_app.hpp"
#include "hal/linux/bus_factory.hpp"
#include "sil/experiment.hpp"
#include "sil/node_options.hpp"
#include "sil/wait_readable.hpp"

using namespace sftc;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*signal*/) { g_stop = 1; }
constexpr int kIdleTimeout_ms = 10000;  // no frame for this long: the plant is gone, exit
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sftc-ecu: the firmware core behind the HAL, on a CAN bus (lockstep: one step per SYNC)"};
  sil::NodeOptions opt;
  opt.add_to(app);
  std::string mode = "lockstep";
  app.add_option("--mode", mode, "lockstep (default); realtime is not implemented yet")
      ->check(CLI::IsMember({"lockstep"}));
  app.footer("Exit status: 0 stopped by SIGINT/SIGTERM or idle, 2 usage or bus error.");
  CLI11_PARSE(app, argc, argv);
  opt.finish();
  if (!opt.run.controller) opt.run.controller = "apid-smc";
  sil::Experiment e;
  if (const int rc = sil::resolve_experiment(opt.run, e); rc != 0) return rc;

  std::string error;
  const auto bus = hal::parse_bus_argument(opt.bus, error);
  if (!bus || bus->kind == hal::BusKind::kInProcess) {
    std::cerr << "sftc-ecu: --bus " << opt.bus << ": " << (bus ? "inproc needs one process (sftc-sil run --bus inproc)" : error) << "\n";
    return 2;
  }
  auto port = hal::open_bus_port(*bus, {}, error);
  if (!port) {
    std::cerr << "sftc-ecu: " << error << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  app::EcuApp ecu(e.params, fw::SupervisorConfig{});
  const auto period_us = static_cast<std::uint64_t>(std::llround(e.period_s * 1e6));
  pollfd pfd{port->read_fd(), POLLIN, 0};
  while (g_stop == 0) {
    if (!sil::wait_readable(pfd, kIdleTimeout_ms)) break;  // idle: nobody drives us any more
    hal::CanFrame frame;
    while (port->receive(frame) == hal::ErrorCode::kOk) {
      std::uint32_t step = 0;
      if (ecu.on_frame(frame, step)) ecu.run_cycle(step, static_cast<std::uint64_t>(step) * period_us, *port);
    }
  }
  const auto& c = ecu.counters();
  std::cerr << "sftc-ecu: " << c.commands_sent << " commands, " << c.sensor_frames << " sensor frames, rejected "
            << c.bad_crc << " crc / " << c.bad_counter << " counter / " << c.out_of_range << " range, "
            << c.missed_cycles << " missed cycles\n";
  return 0;
}
