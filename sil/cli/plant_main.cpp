// sftc-plant: the plant on a CAN bus. Lockstep: it owns simulated time; each period it publishes
// the sensor frames and SYNC, waits for that cycle's valve command (to an absolute deadline),
// applies it with zero-order hold, and writes DIR/trace.csv as it goes. Real time: it follows the
// wall clock on absolute deadlines, applying each command from its arrival time on.
#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "bus/plant_link.hpp"
#include "bus/realtime_loops.hpp"
#include "experiment/experiment.hpp"
#include "experiment/trace.hpp"
#include "experiment/whole_file.hpp"
#include "guarded_main.hpp"
#include "hal/linux/bus_factory.hpp"
#include "hal/linux/realtime.hpp"
#include "hal/linux/udp_can_port.hpp"
#include "node_options.hpp"
#include "readiness.hpp"

using namespace sftc;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*signal*/) {
  g_stop = 1;
}
// Exit statuses beyond 0 ok / 1 non-finite / 2 usage (the harness names them, bus_harness.cpp).
constexpr int kExitPeerLost = 3;
constexpr int kExitStopped = 4;
constexpr int kExitMissedBudget = 5;
struct PeerLost {};
/// The harness says go once every peer is bound; it names a peer that never is well before this.
constexpr std::uint64_t kGoTimeout_ms = 60000;
struct Stopped {};

/// Real time: periods without a new valve command the run may have before it fails.
std::uint64_t missing_budget(std::uint64_t periods) {
  return 53 + periods / 20;  // the supervisor's 3 + 50 cycles, plus 5 %
}

std::string transport_rejects(const hal::PollableCanPort& port) {
  std::string s = std::to_string(port.counters().errors) + " transport rejects";
  if (const auto* udp = dynamic_cast<const hal::UdpCanPort*>(&port))
    s += " (" + std::to_string(udp->rejects().foreign_session) + " of another session)";
  return s + ", " + std::to_string(port.counters().rx_dropped) + " lost in the kernel";
}

/// Writes `write` to path whole (sil::WholeFile); false, said on stderr, on a failure.
bool write_whole(const std::string& path, const std::function<void(std::ostream&)>& write) {
  try {
    sil::write_whole_file(path, write);
    return true;
  } catch (const std::runtime_error& e) {
    std::cerr << "sftc-plant: " << e.what() << "\n";
    return false;
  }
}
/// Lockstep: trace.csv written while the run goes, in constant memory. Rows wait in a short queue
/// and are formatted while the plant waits for the ECU's answer (PlantLink's wait), so the
/// writing is off the critical path; written to path.partial and renamed when whole.
class StreamingTrace {
 public:
  static constexpr std::size_t kMaxPending = 64;  ///< then written at once (no wait came)
  /// False, said on stderr, if the partial file cannot be opened.
  bool open(const std::string& path) {
    try {
      file_.emplace(path, sil::WholeFile::Partial::kShared, buffer_.data(), buffer_.size());
    } catch (const std::runtime_error& e) {
      std::cerr << "sftc-plant: " << e.what() << "\n";
      return false;
    }
    pending_.reserve(kMaxPending);
    sil::write_trace_csv_header(file_->stream());
    return true;
  }
  void add(const sil::TraceRow& row) {
    pending_.push_back(row);
    if (pending_.size() >= kMaxPending) write_pending();
  }
  void write_pending() {
    for (const sil::TraceRow& r : pending_) sil::write_trace_csv_row(file_->stream(), r);
    pending_.clear();
  }
  /// Whole file renamed over path; false (said on stderr, partial removed) on a write failure.
  bool finish() {
    write_pending();
    try {
      file_->commit();
      return true;
    } catch (const std::runtime_error& e) {
      std::cerr << "sftc-plant: " << e.what() << "\n";
      discard();
      return false;
    }
  }
  void discard() { file_.reset(); }

 private:
  std::array<char, 1 << 20> buffer_{};
  std::optional<sil::WholeFile> file_;  ///< after buffer_, which its stream uses
  std::vector<sil::TraceRow> pending_;
};

int run(int argc, char** argv) {
  CLI::App app{"sftc-plant: the 22-state plant on a CAN bus (lockstep: owns simulated time)"};
  sil::NodeOptions opt;
  opt.add_to(app);
  int timeout_ms = 1000;
  app.add_option("--command-timeout", timeout_ms, "wait per cycle for the valve command [ms]")
      ->check(CLI::Range(1, 60000));
  int peer_timeout_ms = 1000;
  app.add_option("--peer-timeout", peer_timeout_ms,
                 "lockstep: no frame at all from the ECU for this long: give up, exit 3 [ms]")
      ->check(CLI::Range(1, 600000));
  std::string mode = "lockstep";
  app.add_option("--mode", mode, "lockstep (default: owns simulated time) or realtime (wall clock)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  int priority = 80;
  app.add_option("--priority", priority, "SCHED_FIFO priority in realtime mode (when permitted)")
      ->check(CLI::Range(1, 99));
  int ready_fd = -1, go_fd = -1;
  sil::add_ready_option(app, ready_fd);
  app.add_option("--go-fd", go_fd,
                 "after --ready-fd, wait for one byte on this inherited descriptor before the "
                 "first frame (the harness sends it once every peer is bound; -1: start at once)");
  app.footer(
      "Writes DIR/trace.csv (whole: written to trace.csv.partial and renamed). Exit status: 0 ok, "
      "1 non-finite or an output could not be written, 2 usage or bus error, 3 lockstep: the ECU "
      "went silent (--peer-timeout), 4 stopped by SIGINT/SIGTERM, 5 realtime: more periods "
      "without a new valve command than the budget (53 + 5 % of the periods).\n" +
      sil::run_limits_help());
  SFTC_NODE_PARSE(app, argc, argv);
  opt.finish();
  if (!opt.run.controller) opt.run.controller = "apid-smc";  // the plant ignores it
  opt.run.mode = mode;  // the real-time duration limit (run_limits_help)
  sil::Experiment e;
  if (const int rc = sil::resolve_experiment_or_report(opt.run, e); rc != 0) return rc;

  std::string error;
  const auto bus = hal::parse_bus_argument(opt.bus, error);
  if (!bus || bus->kind == hal::BusKind::kInProcess) {
    std::cerr << "sftc-plant: --bus " << opt.bus << ": "
              << (bus ? "inproc needs one process" : error) << "\n";
    return 2;
  }
  hal::BusPortOptions port_options;
  port_options.session = opt.session;
  port_options.udp_bound_ports_only = mode != "realtime";  // lockstep: not to the empty slots
  auto port = hal::open_bus_port(*bus, port_options, error);
  if (!port) {
    std::cerr << "sftc-plant: " << error << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  sil::signal_ready(ready_fd);
  if (!sil::wait_for_go(go_fd, kGoTimeout_ms, &g_stop)) {
    std::cerr << "sftc-plant: no go from the harness (it is gone, or a signal came)\n";
    return kExitStopped;
  }
  const std::string dir = opt.run.out_dir ? *opt.run.out_dir : "out/plant-node";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "sftc-plant: cannot create " << dir << ": " << ec.message() << "\n";
    return 1;
  }
  const bool lockstep = mode != "realtime";
  auto streamed = std::make_unique<StreamingTrace>();
  if (lockstep && !streamed->open(dir + "/trace.csv")) return 1;
  // Each period's wait ends at one absolute deadline: datagrams that are not the answer (a flood,
  // another run's) cannot keep extending it. No frame at all from the ECU for the peer timeout:
  // it is gone, give up rather than wait out every remaining period.
  std::uint32_t waiting_step = 0xFFFFFFFFU;
  std::uint64_t deadline_ns = 0, last_heard_ns = hal::rt::monotonic_ns(), heard = 0;
  sil::PlantLink* link_ptr = nullptr;
  sil::PlantLink link(
      *port,
      [&] {
        streamed->write_pending();  // the ECU is computing its answer: format the rows meanwhile
        const std::uint64_t now = hal::rt::monotonic_ns();
        if (link_ptr->counters().frames_heard != heard) {
          heard = link_ptr->counters().frames_heard;
          last_heard_ns = now;
        }
        if (g_stop != 0) throw Stopped{};
        if (now - last_heard_ns >= static_cast<std::uint64_t>(peer_timeout_ms) * 1000000ULL)
          throw PeerLost{};
        if (link_ptr->step() != waiting_step) {
          waiting_step = link_ptr->step();
          deadline_ns = now + static_cast<std::uint64_t>(timeout_ms) * 1000000ULL;
        }
        const std::uint64_t until = std::min<std::uint64_t>(
            deadline_ns, last_heard_ns + static_cast<std::uint64_t>(peer_timeout_ms) * 1000000ULL);
        // Frames the port took after the last command are there already: no wait for them.
        return hal::rt::wait_receivable_spin_until_ns(*port, until, &g_stop) || g_stop != 0 ||
               hal::rt::monotonic_ns() < deadline_ns;
      },
      sil::PlantLink::kDefaultHoldCycles, e.scenario.plant.bypass.open_on_timeout);
  link_ptr = &link;
  sil::PlantRealtimeReport rt;
  const auto t0 = std::chrono::steady_clock::now();
  sil::RunResult result;
  try {
    if (mode == "realtime") {
      hal::rt::enter_realtime("sftc-plant", priority);
      result = sil::run_plant_realtime(sil::run_config(e), *port, {}, g_stop, rt);
    } else {
      sil::RunConfig config = sil::run_config(e);
      config.on_row = [&](const sil::TraceRow& row) { streamed->add(row); };
      result = sil::run_loop(config, std::ref(link));
    }
  } catch (const std::invalid_argument& err) {
    streamed->discard();
    std::cerr << "sftc-plant: " << err.what() << "\n";
    return 2;
  } catch (const PeerLost&) {
    streamed->discard();
    std::cerr << "sftc-plant: no frame from the ECU for " << peer_timeout_ms << " ms at step "
              << link.step() << ": the ECU is gone; giving up (" << transport_rejects(*port)
              << ")\n";
    return kExitPeerLost;
  } catch (const Stopped&) {
    streamed->discard();
    std::cerr << "sftc-plant: stopped by a signal at step " << link.step() << "\n";
    return kExitStopped;
  }
  if (g_stop != 0) {  // realtime: the loop ended early
    streamed->discard();
    std::cerr << "sftc-plant: stopped by a signal\n";
    return kExitStopped;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (lockstep ? !streamed->finish() : !write_whole(dir + "/trace.csv", [&](std::ostream& out) {
        sil::write_trace_csv(out, result.trace);
      }))
    return 1;
  if (mode == "realtime") {
    const std::uint64_t periods = rt.wake_lateness_us.count();
    const bool over_budget = rt.missing_commands > missing_budget(periods);
    std::cerr << "sftc-plant: realtime " << rt.commands << " periods with a new command, "
              << rt.missing_commands << " without (budget " << missing_budget(periods) << "), "
              << rt.rejected << " rejected, " << rt.missed_deadlines
              << " missed deadlines; wake lateness " << rt.wake_lateness_us.summary() << "; "
              << transport_rejects(*port) << "; wrote " << dir << "/trace.csv\n";
    if (!write_whole(dir + "/plant_timing.json", [&](std::ostream& j) {
          j << "{\"periods\": " << periods << ", \"missed_deadlines\": " << rt.missed_deadlines
            << ", \"missing_commands\": " << rt.missing_commands
            << ", \"missing_budget\": " << missing_budget(periods)
            << ", \"over_budget\": " << (over_budget ? "true" : "false")
            << ", \"wake_lateness_us\": " << rt.wake_lateness_us.json() << "}\n";
        }))
      return 1;
    if (over_budget) {
      std::cerr << "sftc-plant: error: " << rt.missing_commands
                << " periods without a new valve command exceed the budget of "
                << missing_budget(periods) << ": the run had no controller for part of it\n";
      return kExitMissedBudget;
    }
    return result.finite ? 0 : 1;
  }
  const auto& c = link.counters();
  std::cerr << "sftc-plant: " << c.commands << " commands applied, " << c.missing_commands
            << " missing, " << c.rejected << " rejected, " << transport_rejects(*port) << "; "
            << e.scenario.duration_s << " s simulated in " << wall_s << " s ("
            << e.scenario.duration_s / wall_s << "x real time); wrote " << dir << "/trace.csv\n";
  return result.finite ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return sftc::sil::guarded_main("sftc-plant", run, argc, argv);
}
