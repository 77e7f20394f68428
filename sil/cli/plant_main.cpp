// sftc-plant: the plant on a CAN bus. Lockstep: it owns simulated time; each period it publishes
// the sensor frames and SYNC, waits for that cycle's valve command (with a timeout), applies it
// with zero-order hold, and writes DIR/trace.csv at the end. Real time: it follows the wall clock
// on absolute deadlines, applying each command from its arrival time on.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bus/plant_link.hpp"
#include "bus/realtime_loops.hpp"
#include "experiment/experiment.hpp"
#include "experiment/trace.hpp"
#include "hal/linux/bus_factory.hpp"
#include "hal/linux/realtime.hpp"
#include "node_options.hpp"

using namespace sftc;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*signal*/) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sftc-plant: the 22-state plant on a CAN bus (lockstep: owns simulated time)"};
  sil::NodeOptions opt;
  opt.add_to(app);
  int timeout_ms = 1000;
  app.add_option("--command-timeout", timeout_ms, "wait per cycle for the valve command [ms]");
  std::string mode = "lockstep";
  app.add_option("--mode", mode, "lockstep (default: owns simulated time) or realtime (wall clock)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  int priority = 80;
  app.add_option("--priority", priority, "SCHED_FIFO priority in realtime mode (when permitted)");
  app.footer("Writes DIR/trace.csv. Exit status: 0 ok, 1 non-finite, 2 usage or bus error.");
  CLI11_PARSE(app, argc, argv);
  opt.finish();
  if (!opt.run.controller) opt.run.controller = "apid-smc";  // the plant ignores it
  sil::Experiment e;
  if (const int rc = sil::resolve_experiment_or_report(opt.run, e); rc != 0) return rc;

  std::string error;
  const auto bus = hal::parse_bus_argument(opt.bus, error);
  if (!bus || bus->kind == hal::BusKind::kInProcess) {
    std::cerr << "sftc-plant: --bus " << opt.bus << ": "
              << (bus ? "inproc needs one process" : error) << "\n";
    return 2;
  }
  auto port = hal::open_bus_port(*bus, {}, error);
  if (!port) {
    std::cerr << "sftc-plant: " << error << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const int fd = port->read_fd();
  sil::PlantLink link(*port,
                      [&] { return hal::rt::wait_readable_spin_then_block(fd, timeout_ms); });
  sil::PlantRealtimeReport rt;
  const auto t0 = std::chrono::steady_clock::now();
  sil::RunResult result;
  try {
    if (mode == "realtime") {
      hal::rt::enter_realtime("sftc-plant", priority);
      result = sil::run_plant_realtime(sil::run_config(e), *port, {}, g_stop, rt);
    } else {
      result = sil::run_loop(sil::run_config(e), std::ref(link));
    }
  } catch (const std::invalid_argument& err) {
    std::cerr << "sftc-plant: " << err.what() << "\n";
    return 2;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string dir = opt.run.out_dir ? *opt.run.out_dir : "out/plant-node";
  std::filesystem::create_directories(dir);
  std::ofstream out(dir + "/trace.csv");
  sil::write_trace_csv(out, result.trace);
  if (mode == "realtime") {
    std::cerr << "sftc-plant: realtime " << rt.commands << " periods with a new command, "
              << rt.missing_commands << " without, " << rt.rejected << " rejected, "
              << rt.missed_deadlines << " missed deadlines; wake lateness "
              << rt.wake_lateness_us.summary() << "; wrote " << dir << "/trace.csv\n";
    std::ofstream j(dir + "/plant_timing.json");
    j << "{\"periods\": " << rt.wake_lateness_us.count()
      << ", \"missed_deadlines\": " << rt.missed_deadlines
      << ", \"missing_commands\": " << rt.missing_commands
      << ", \"wake_lateness_us\": " << rt.wake_lateness_us.json() << "}\n";
    return result.finite ? 0 : 1;
  }
  const auto& c = link.counters();
  std::cerr << "sftc-plant: " << c.commands << " commands applied, " << c.missing_commands
            << " missing, " << c.rejected << " rejected; " << e.scenario.duration_s
            << " s simulated in " << wall_s << " s (" << e.scenario.duration_s / wall_s
            << "x real time); wrote " << dir << "/trace.csv\n";
  return result.finite ? 0 : 1;
}
