// sftc-ecu: the firmware ECU application behind the Linux HAL, on a CAN bus. Lockstep: one control
// cycle per SYNC frame, time taken from the SYNC step (the plant owns simulated time). Real time:
// a fixed-rate loop on absolute deadlines, started by the plant's first SENSORS frame.
#include <CLI/CLI.hpp>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "app/ecu_app.hpp"
#include "app/frame_builder.hpp"
#include "app/lockstep_ecu.hpp"
#include "bus/realtime_loops.hpp"
#include "experiment/experiment.hpp"
#include "experiment/whole_file.hpp"
#include "guarded_main.hpp"
#include "hal/linux/bus_factory.hpp"
#include "hal/linux/realtime.hpp"
#include "hal/linux/udp_can_port.hpp"
#include "node_options.hpp"
#include "protocol/messages.hpp"
#include "protocol/suspension_dbc.hpp"
#include "readiness.hpp"

using namespace sftc;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*signal*/) {
  g_stop = 1;
}
constexpr int kExitStopped = 4;
constexpr int kIdleTimeout_ms = 10000;  // no frame for this long: the plant is gone, exit

void print_counters(const app::EcuApp& ecu, const hal::PollableCanPort& port) {
  const auto& c = ecu.counters();
  std::cerr << "sftc-ecu: " << c.commands_sent << " commands, " << c.sensor_frames
            << " sensor frames, rejected " << c.bad_crc << " crc / " << c.bad_counter
            << " counter / " << c.out_of_range << " range, " << c.missed_cycles
            << " missed cycles; " << port.counters().errors << " transport rejects";
  if (const auto* udp = dynamic_cast<const hal::UdpCanPort*>(&port))
    std::cerr << " (" << udp->rejects().foreign_session << " of another session)";
  std::cerr << ", " << port.counters().rx_dropped << " lost in the kernel\n";
}

/// Spools closed, on the bus, as the last word of an ECU that stops: whoever still listens
/// (a plant that was only stalled) holds a safe command, not the last active one.
void send_closed_spools(hal::CanPort& port, std::uint32_t step) {
  hal::CanFrame frame = app::frame_for(protocol::dbc::kValveCommand);
  protocol::encode(protocol::ValveCommandFrame{}, static_cast<std::uint8_t>(step & 0x0FU),
                   frame.data.data(), frame.data.size());
  port.send(frame);
}

int run_realtime(app::EcuApp& ecu, hal::PollableCanPort& port, std::uint64_t period_us,
                 std::uint64_t window_us, int priority, const sil::NodeOptions& opt) {
  hal::rt::enter_realtime("sftc-ecu", priority);
  sil::EcuRealtimeOptions o;
  o.period_us = period_us;
  o.sensor_window_us = window_us;
  sil::EcuRealtimeReport r;
  sil::run_ecu_realtime(ecu, port, o, g_stop, r);
  send_closed_spools(port, static_cast<std::uint32_t>(r.cycles));
  print_counters(ecu, port);
  std::cerr << "sftc-ecu: realtime " << r.cycles << " cycles, " << r.missed_deadlines
            << " missed deadlines, " << r.stale_cycles
            << " without a fresh sensor frame; wake lateness " << r.wake_lateness_us.summary()
            << "; compute " << r.compute_us.summary() << "\n";
  if (opt.run.out_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*opt.run.out_dir, ec);
    try {
      sil::write_whole_file(*opt.run.out_dir + "/ecu_timing.json", [&r](std::ostream& j) {
        j << "{\"cycles\": " << r.cycles << ", \"missed_deadlines\": " << r.missed_deadlines
          << ", \"stale_cycles\": " << r.stale_cycles
          << ",\n \"wake_lateness_us\": " << r.wake_lateness_us.json()
          << ",\n \"period_us\": " << r.period_us.json()
          << ",\n \"compute_us\": " << r.compute_us.json() << "}\n";
      });
    } catch (const std::runtime_error& e) {
      std::cerr << "sftc-ecu: " << e.what() << "\n";
      return 1;
    }
  }
  return g_stop != 0 ? kExitStopped : 0;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sftc-ecu: the firmware core behind the HAL, on a CAN bus (lockstep: one step per SYNC)"};
  sil::NodeOptions opt;
  opt.add_to(app);
  std::string mode = "lockstep";
  app.add_option("--mode", mode, "lockstep (default: one cycle per SYNC) or realtime (fixed rate)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  int priority = 80;
  app.add_option("--priority", priority, "SCHED_FIFO priority in realtime mode (when permitted)")
      ->check(CLI::Range(1, 99));
  std::uint64_t window_us = 500;
  app.add_option("--sensor-window", window_us,
                 "realtime: wait after a deadline for its SENSORS frame [us]")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1000000}));
  int ready_fd = -1;
  sil::add_ready_option(app, ready_fd);
  app.footer(
      "Realtime writes DIR/ecu_timing.json (with --out); when the plant goes quiet the ECU runs on "
      "until its supervisor is SAFE (3 + 50 cycles) and says so in ECU_STATUS, and sends closed "
      "spools before it stops. Exit status: 0 idle (realtime: the plant went quiet), 1 an output "
      "could not be written, 2 usage or bus error, 4 stopped by SIGINT/SIGTERM (so that a harness "
      "tells a stopped ECU from one whose plant finished).\n" +
      sil::run_limits_help());
  SFTC_NODE_PARSE(app, argc, argv);
  opt.finish();
  if (!opt.run.controller) opt.run.controller = "apid-smc";
  sil::Experiment e;
  if (const int rc = sil::resolve_experiment_or_report(opt.run, e); rc != 0) return rc;

  std::string error;
  const auto bus = hal::parse_bus_argument(opt.bus, error);
  if (!bus || bus->kind == hal::BusKind::kInProcess) {
    std::cerr << "sftc-ecu: --bus " << opt.bus << ": "
              << (bus ? "inproc needs one process (sftc-sil run --bus inproc)" : error) << "\n";
    return 2;
  }
  hal::BusPortOptions port_options;
  port_options.session = opt.session;
  port_options.udp_bound_ports_only = mode != "realtime";  // lockstep: not to the empty slots
  auto port = hal::open_bus_port(*bus, port_options, error);
  if (!port) {
    std::cerr << "sftc-ecu: " << error << "\n";
    return 2;
  }
  sil::signal_ready(ready_fd);  // bound: frames sent to the bus from now on reach us
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  app::EcuApp ecu(e.params, app::SupervisorConfig{});
  const std::uint64_t period_us = app::period_us_of(e.params);
  if (mode == "realtime") return run_realtime(ecu, *port, period_us, window_us, priority, opt);
  app::LockstepEcu lockstep(ecu, period_us);
  while (g_stop == 0) {
    // Idle: nobody drives us any more. A signal ends the wait (and the loop) at once.
    const std::uint64_t until = hal::rt::monotonic_ns() + kIdleTimeout_ms * 1000000ULL;
    if (!hal::rt::wait_receivable_spin_until_ns(*port, until, &g_stop)) break;
    lockstep.service(*port);
  }
  print_counters(ecu, *port);
  return g_stop != 0 ? kExitStopped : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sftc::sil::guarded_main("sftc-ecu", run, argc, argv);
}
