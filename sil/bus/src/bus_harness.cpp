#include "bus/bus_harness.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <random>
#include <utility>

#include "bus/fault_injection.hpp"
#include "bus/realtime_loops.hpp"
#include "bus/send_order.hpp"
#include "canlog/candump_log.hpp"
#include "experiment/whole_file.hpp"
#include "hal/linux/bus_factory.hpp"
#include "hal/linux/udp_can_port.hpp"
#include "protocol/suspension_dbc.hpp"

namespace sftc::sil {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int /*signal*/) {
  g_interrupted = 1;
}

constexpr std::uint16_t kFallbackUdpPort = 47000;
constexpr useconds_t kRecorderBatch_us = 1000;
constexpr int kRecorderBuffer_bytes = 32 << 20;
/// How long the recorder holds a frame for one sent earlier to come (SendOrder): a datagram
/// takes microseconds from its sender's stamp to the socket, a descheduled sender milliseconds.
constexpr std::uint64_t kSendOrderWindow_us = 50000;
/// After SIGTERM, a child has this long to flush and exit before SIGKILL.
constexpr std::uint64_t kStopGrace_ns = 700000000ULL;
/// After a whole run, the proxy's time to give its verdict (its exit status) after SIGTERM: it
/// exits in milliseconds, so this is paid only by a proxy that hangs.
constexpr std::uint64_t kProxyVerdictGrace_ns = 30000000000ULL;
/// A child stopped (SIGSTOP) this long holds the whole run: it ends, naming the child.
constexpr std::uint64_t kStoppedLimit_ns = 1000000000ULL;
constexpr std::uint64_t kStoppedCheck_ns = 100000000ULL;
/// A child that has not bound its bus endpoint this long after its start is named and the run
/// ends (start-up is milliseconds; this covers a loaded machine under ASan).
constexpr std::uint64_t kReadyTimeout_ns = 20000000000ULL;

std::string sibling(const std::string& name) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path(".") : self.parent_path()) / name;
}

/// The child's pid, or -1 (fork failed, said on stderr): never a pid to kill or wait for.
/// `inherit` are the descriptors (opened close-on-exec) this child alone keeps across exec.
pid_t spawn(const std::string& exe, const std::vector<std::string>& args,
            std::initializer_list<int> inherit = {}) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) std::perror(("fork for " + exe).c_str());
  if (pid != 0) return pid;
  // The child dies with the harness (SIGKILL included): SIGTERM lets it stop cleanly. It stays in
  // the harness's process group, so Ctrl-C reaches the whole run.
  // The harness's handlers must not swallow a SIGTERM meant for the child before its exec.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(1);  // the harness died before prctl took effect
  for (const int fd : inherit) fcntl(fd, F_SETFD, 0);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(exe.c_str(), argv.data());
  std::perror(("exec " + exe).c_str());
  _exit(127);
}

/// The bus behind the fault-injecting proxy: the next udp range, or the next vcan (created as
/// root when missing). Empty and `error` when there is none.
std::string ecu_side_bus(const std::string& bus, std::string& error) {
  if (bus.rfind("udp:", 0) == 0) {
    const int port = std::stoi(bus.substr(4)) + 4;
    if (port > 65535 - 3) {  // the range PORT+4 .. PORT+7 must fit
      error = "no udp range above " + bus + " for the ECU's side";
      return {};
    }
    return "udp:" + std::to_string(port);
  }
  const auto digits = bus.find_last_not_of("0123456789");
  if (digits == std::string::npos || digits + 1 == bus.size()) {
    error = "the ECU's side of " + bus + " must be the next interface (e.g. vcan0 -> vcan1); " +
            bus + " has no number";
    return {};
  }
  std::string next =
      bus.substr(0, digits + 1) + std::to_string(std::stoi(bus.substr(digits + 1)) + 1);
  if (geteuid() == 0 && next.rfind("vcan", 0) == 0) {
    const std::string cmd = "ip link add dev " + next + " type vcan 2>/dev/null; ip link set up " +
                            next + " 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) {
      error = "cannot create " + next;
      return {};
    }
  }
  return next;
}

/// SocketCAN when the kernel has it (creating a vcan interface as root if missing), else the
/// loopback transport; says which in one line.
std::unique_ptr<hal::PollableCanPort> open_recorder(std::string& bus_text, std::string& error,
                                                    std::uint32_t session) {
  auto bus = hal::parse_bus_argument(bus_text, error);
  if (!bus) return nullptr;
  hal::BusPortOptions options;
  options.session = session;
  options.udp_stamp_send_time = true;  // bus.log in send order (SendOrder)
  auto port = hal::open_bus_port(*bus, options, error);
  if (port || bus->kind != hal::BusKind::kSocketCan) return port;
  if (geteuid() == 0 && bus->interface_name.rfind("vcan", 0) == 0) {
    const std::string& n = bus->interface_name;
    const std::string cmd =
        "ip link add dev " + n + " type vcan 2>/dev/null; ip link set up " + n + " 2>/dev/null";
    if (std::system(cmd.c_str()) == 0) port = hal::open_bus_port(*bus, options, error);
    if (port) return port;
  }
  std::cerr << "sftc-sil: " << bus_text << " unavailable (" << error
            << "); using the loopback transport udp:" << kFallbackUdpPort << "\n";
  bus_text = "udp:" + std::to_string(kFallbackUdpPort);
  bus = hal::parse_bus_argument(bus_text, error);
  return bus ? hal::open_bus_port(*bus, options, error) : nullptr;
}

/// "exit N" or "killed by signal N", for a wait status.
std::string describe(int status) {
  if (WIFSIGNALED(status)) {
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "exit " + std::to_string(WEXITSTATUS(status));
}

/// True when the process is stopped (SIGSTOP, SIGTSTP, a debugger): state T or t.
bool is_stopped(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(stat, text);
  const auto paren = text.rfind(')');
  return paren != std::string::npos && paren + 2 < text.size() &&
         (text[paren + 2] == 'T' || text[paren + 2] == 't');
}

/// SIGTERM, then SIGKILL after the grace time: a child never holds the run up (a stopped one is
/// continued so that it can take the SIGTERM).
/// The byte waiting on `fd` (the proxy's --verdict-fd), or 0 (none yet, EOF, no pipe).
char read_verdict(int fd) {
  if (fd < 0) return 0;
  pollfd p{fd, POLLIN, 0};
  char byte = 0;
  if (poll(&p, 1, 0) == 1 && read(fd, &byte, 1) == 1) return byte;
  return 0;
}

/// SIGTERM, then SIGKILL after the grace time: a child never holds the run up (a stopped one is
/// continued so that it can take the SIGTERM). With `verdict_fd`, the child's verdict byte read
/// from it (0: none) ends the wait for its exit after kStopGrace_ns: an ASan exit (the leak
/// check) on a loaded machine was seen to hang for over 30 s after the proxy had said all.
/// True when it had to send the SIGKILL.
bool stop_child(pid_t pid, int& status, std::uint64_t grace_ns = kStopGrace_ns, int verdict_fd = -1,
                char* verdict = nullptr) {
  if (pid <= 0) return false;
  kill(pid, SIGTERM);
  if (is_stopped(pid)) kill(pid, SIGCONT);
  std::uint64_t until = hal::rt::monotonic_ns() + grace_ns;
  bool killed = false;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    const std::uint64_t now = hal::rt::monotonic_ns();
    if (verdict != nullptr && *verdict == 0 && (*verdict = read_verdict(verdict_fd)) != 0)
      until = std::min(until, now + kStopGrace_ns);
    if (now > until) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      killed = true;
      break;
    }
    usleep(2000);
  }
  if (verdict != nullptr && *verdict == 0) *verdict = read_verdict(verdict_fd);
  return killed;
}

/// What sftc-plant's exit status means (plant_main.cpp).
std::string plant_failure(int status) {
  if (!WIFEXITED(status)) return "sftc-plant " + describe(status);
  switch (WEXITSTATUS(status)) {
    case 3:
      return "sftc-plant gave up: no frame from sftc-ecu (the ECU died or went silent)";
    case 4:
      return "sftc-plant stopped by a signal";
    case 5:
      return "sftc-plant: real-time periods without a valve command beyond the budget";
    default:
      return "sftc-plant failed (" + describe(status) + ")";
  }
}

/// A pipe whose write end one child gets as --ready-fd: one byte once its bus endpoint is bound.
/// Both ends close-on-exec; spawn() hands the write end to its child alone, so EOF before the
/// byte means that child is gone.
struct ReadyPipe {
  const char* child = "";
  pid_t* pid = nullptr;
  int fds[2] = {-1, -1};
  bool ready = false;
  bool open(const char* name, pid_t* child_pid) {
    child = name;
    pid = child_pid;
    return pipe2(fds, O_CLOEXEC) == 0;
  }
  void close_write() {
    if (fds[1] >= 0) close(fds[1]);
    fds[1] = -1;
  }
  ~ReadyPipe() {
    close_write();
    if (fds[0] >= 0) close(fds[0]);
  }
};

/// Waits until every child in `pipes` has said it is bound; otherwise the failure naming the
/// child that never did (and why), "interrupted", or empty on success.
std::string await_ready(const std::vector<ReadyPipe*>& pipes, std::uint64_t timeout_ns) {
  const std::uint64_t until = hal::rt::monotonic_ns() + timeout_ns;
  for (;;) {
    std::vector<pollfd> fds;
    std::vector<ReadyPipe*> waiting;
    for (ReadyPipe* p : pipes) {
      if (p->ready) continue;
      fds.push_back({p->fds[0], POLLIN, 0});
      waiting.push_back(p);
    }
    if (waiting.empty()) return {};
    if (g_interrupted != 0) return "interrupted";
    const std::uint64_t now = hal::rt::monotonic_ns();
    if (now >= until) {
      return std::string(waiting.front()->child) +
             " did not become ready (bind its bus endpoint) " + "within " +
             std::to_string(timeout_ns / 1000000000ULL) + " s";
    }
    const timespec left = hal::rt::to_timespec(std::min<std::uint64_t>(until - now, 100000000ULL));
    if (ppoll(fds.data(), fds.size(), &left, nullptr) <= 0) continue;  // timeout, EINTR: re-check
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      char byte = 0;
      const ssize_t n = read(fds[i].fd, &byte, 1);
      if (n == 1) {
        waiting[i]->ready = true;
      } else if (n == 0) {  // the write end closed without a byte: the child is gone
        int status = 0;
        const std::string how = waitpid(*waiting[i]->pid, &status, 0) == *waiting[i]->pid
                                    ? " (" + describe(status) + ")"
                                    : std::string();
        *waiting[i]->pid = -1;
        return std::string(waiting[i]->child) + " exited before it was ready" + how;
      }
    }
  }
}

/// Outputs a bus run writes into DIR: a run into an existing DIR removes the previous run's, so a
/// failed run never leaves them beside its own.
constexpr const char* kRunOutputs[] = {"bus.log",          "trace.csv",         "metrics.json",
                                       "bus_latency.json", "ecu_timing.json",   "plant_timing.json",
                                       "bus.log.partial",  "trace.csv.partial", "trace.bin"};

}  // namespace

int run_over_bus(const BusRunRequest& request, RunResult& result) {
  std::string bus = request.bus, error;
  for (const auto& r : request.inject) {  // a usage error, before any process starts
    if (!parse_fault_rule(r, error)) {
      std::cerr << "error: --inject " << error << "\n";
      return 2;
    }
  }
  try {
    std::filesystem::create_directories(request.out_dir);
    for (const char* name : kRunOutputs) {
      const std::filesystem::path p = std::filesystem::path(request.out_dir) / name;
      if (std::filesystem::is_symlink(p) || !std::filesystem::is_directory(p))
        std::filesystem::remove(p);
    }
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "error: --out " << request.out_dir << ": " << e.code().message() << "\n";
    return 2;
  }
  if (!std::filesystem::is_directory(request.out_dir)) {
    std::cerr << "error: --out " << request.out_dir << ": not a directory\n";
    return 2;
  }
  // The run's own bus: every datagram carries this id; the children and the recorder drop any
  // other (a concurrent run on an overlapping range, a leftover process).
  std::uint32_t session = 0;
  {
    std::random_device rd;
    while (session == 0) session = static_cast<std::uint32_t>(rd());
  }
  auto recorder = open_recorder(bus, error, session);
  if (!recorder) {
    std::cerr << "error: --bus " << request.bus << ": " << error << "\n";
    return 2;
  }
  // The recorder must not lose a frame while the lockstep pair keeps both cores busy: a deep
  // receive buffer (FORCE works as root past rmem_max; otherwise the kernel caps it).
  const int rcvbuf = kRecorderBuffer_bytes;
  if (setsockopt(recorder->read_fd(), SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0) {
    setsockopt(recorder->read_fd(), SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  }
  // Written under a temporary name and renamed when whole: a reader never sees a torn log.
  std::optional<WholeFile> log_file;
  try {
    log_file.emplace(request.out_dir + "/bus.log");
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  std::ostream& log = log_file->stream();
  const bool udp = bus.rfind("udp:", 0) == 0;
  const std::string iface = udp ? "udp" + bus.substr(4) : bus;

  std::vector<std::string> common{"--bus", bus};
  if (udp) common.insert(common.end(), {"--session", std::to_string(session)});
  common.insert(common.end(), request.child_args.begin(), request.child_args.end());
  if (request.realtime)
    common.insert(common.end(), {"--mode", "realtime", "--out", request.out_dir});
  auto plant_args = common;
  // The harness sees a dead or stopped ECU itself (waitpid, /proc) and ends the run within a
  // second; the plant's own peer timeout is only its backstop here. At 1 s (the default, for a
  // plant started by hand) a loaded 2-core machine has ended healthy runs (CI, ASan).
  if (!request.realtime)
    plant_args.insert(plant_args.end(), {"--out", request.out_dir, "--peer-timeout", "10000"});
  pid_t proxy = -1;
  std::vector<std::string> proxy_args;
  if (!request.inject.empty()) {
    const std::string ecu_bus = ecu_side_bus(bus, error);
    if (ecu_bus.empty()) {
      std::cerr << "error: --inject: " << error << "\n";
      return 2;
    }
    proxy_args = {"--plant-bus", bus, "--ecu-bus", ecu_bus};
    if (udp) proxy_args.insert(proxy_args.end(), {"--session", std::to_string(session)});
    for (const auto& r : request.inject) proxy_args.insert(proxy_args.end(), {"--inject", r});
    common[1] = ecu_bus;
    // Commands the proxy drops must not stall the lockstep plant for the default second.
    plant_args.insert(plant_args.end(), {"--command-timeout", "50"});
  }
  // Every child starts at once and says when its endpoint is bound (--ready-fd); the plant sends
  // its first frame only when all have (--go-fd): no frame of the run is sent into the void, so
  // the proxy counts every frame from the first and --inject indices are exact under any load.
  ReadyPipe ecu_ready, plant_ready, proxy_ready;
  ReadyPipe proxy_verdict;  // --verdict-fd: its exit status's verdict before it exits
  int go[2] = {-1, -1};
  pid_t ecu = -1, plant = -1;
  if (!ecu_ready.open("sftc-ecu", &ecu) || !plant_ready.open("sftc-plant", &plant) ||
      (!proxy_args.empty() && (!proxy_ready.open("sftc-can-proxy", &proxy) ||
                               !proxy_verdict.open("sftc-can-proxy", &proxy))) ||
      pipe2(go, O_CLOEXEC) != 0) {
    std::cerr << "error: pipe: " << std::strerror(errno) << "\n";
    return 1;
  }
  const auto with_ready = [](std::vector<std::string> args, const ReadyPipe& p) {
    args.insert(args.end(), {"--ready-fd", std::to_string(p.fds[1])});
    return args;
  };
  plant_args.insert(plant_args.end(), {"--go-fd", std::to_string(go[0])});
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  if (!proxy_args.empty()) {
    proxy_args.insert(proxy_args.end(), {"--verdict-fd", std::to_string(proxy_verdict.fds[1])});
    proxy = spawn(sibling("sftc-can-proxy"), with_ready(proxy_args, proxy_ready),
                  {proxy_ready.fds[1], proxy_verdict.fds[1]});
  }
  ecu = spawn(sibling("sftc-ecu"), with_ready(common, ecu_ready), {ecu_ready.fds[1]});
  plant = spawn(sibling("sftc-plant"), with_ready(plant_args, plant_ready),
                {plant_ready.fds[1], go[0]});
  ecu_ready.close_write();
  plant_ready.close_write();
  proxy_ready.close_write();
  proxy_verdict.close_write();
  close(go[0]);
  std::string not_ready;
  if (ecu < 0 || plant < 0 || (!proxy_args.empty() && proxy < 0)) {
    not_ready = "a child could not be started";
  } else {
    std::vector<ReadyPipe*> pipes{&ecu_ready, &plant_ready};
    if (!proxy_args.empty()) pipes.push_back(&proxy_ready);
    not_ready = await_ready(pipes, kReadyTimeout_ns);
  }
  if (not_ready.empty()) {
    const char byte = 'G';
    if (write(go[1], &byte, 1) != 1) not_ready = "cannot signal sftc-plant to start";
  }
  close(go[1]);
  if (!not_ready.empty()) {
    std::cerr << "error: " << not_ready << "; children stopped\n";
    int status = 0;
    stop_child(plant, status);
    stop_child(ecu, status);
    stop_child(proxy, status);
    log_file.reset();  // no bus.log of a run that never started
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    return 1;
  }

  int plant_status = 0, ecu_status = 0, proxy_status = 0;
  bool plant_done = false, ecu_done = false;
  std::string failure;  // who ended the run early, and how
  // Sensor frame to command frame, as sent on the bus (send times on a udp bus, kernel receive
  // times on SocketCAN).
  TimingStats latency_us;
  std::uint64_t last_sensors_us = 0;
  const std::function<void(const hal::CanFrame&)> log_frame = [&](const hal::CanFrame& f) {
    log << format_candump_line(f.timestamp_us, iface, f) << '\n';
    if (f.id == protocol::dbc::kSensors.can_id) last_sensors_us = f.timestamp_us;
    if (f.id == protocol::dbc::kValveCommand.can_id && last_sensors_us != 0) {
      // The first command after a sensor frame answers it; one without a new frame is stale.
      latency_us.add(static_cast<double>(f.timestamp_us) - static_cast<double>(last_sensors_us));
      last_sensors_us = 0;
    }
  };
  // Over udp the frames carry their send times and come in delivery order: bus.log is written
  // in send order. SocketCAN delivers in bus order with receive times: written as they come.
  SendOrder in_send_order(kSendOrderWindow_us);
  const auto drain = [&] {
    hal::CanFrame f;
    while (recorder->receive(f) == hal::ErrorCode::kOk) {
      if (udp)
        in_send_order.add(f);
      else
        log_frame(f);
    }
    in_send_order.release(hal::rt::monotonic_ns() / 1000U, log_frame);
  };
  const std::pair<const char*, const pid_t*> children[] = {
      {"sftc-plant", &plant}, {"sftc-ecu", &ecu}, {"sftc-can-proxy", &proxy}};
  std::uint64_t stopped_since_ns[3] = {0, 0, 0}, next_check_ns = 0;
  while (!plant_done && g_interrupted == 0) {
    const std::uint64_t now_ns = hal::rt::monotonic_ns();
    if (now_ns >= next_check_ns) {  // a stopped child stalls the lockstep pair for good
      next_check_ns = now_ns + kStoppedCheck_ns;
      for (std::size_t i = 0; i < 3 && failure.empty(); ++i) {
        const pid_t pid = *children[i].second;
        if (pid <= 0 || (i == 1 && ecu_done) || !is_stopped(pid)) {
          stopped_since_ns[i] = 0;
        } else if (stopped_since_ns[i] == 0) {
          stopped_since_ns[i] = now_ns;
        } else if (now_ns - stopped_since_ns[i] >= kStoppedLimit_ns) {
          failure = std::string(children[i].first) + " was stopped (SIGSTOP) for over 1 s";
        }
      }
      if (!failure.empty()) break;
    }
    // Drain in batches: waking per frame would steal the cores the lockstep pair spins on. At
    // 20x real time 1 ms of wall time is ~80 datagrams, well inside the socket's receive buffer;
    // a loss would still be counted and reported below.
    usleep(kRecorderBatch_us);
    drain();
    if (waitpid(plant, &plant_status, WNOHANG) == plant) plant_done = true;
    if (!ecu_done && waitpid(ecu, &ecu_status, WNOHANG) == ecu) {
      // Exit 0 is the ECU's idle stop (the plant may still be writing its trace, slowly in a VM);
      // a plant left without its ECU gives up on its own within its peer timeout.
      ecu_done = true;
      if (!WIFEXITED(ecu_status) || WEXITSTATUS(ecu_status) != 0) {
        failure = WIFEXITED(ecu_status) && WEXITSTATUS(ecu_status) == 4
                      ? "sftc-ecu stopped by SIGINT/SIGTERM (exit 4)"
                      : "sftc-ecu died (" + describe(ecu_status) + ")";
        break;
      }
    }
    // The proxy lives as long as the run: if it goes, the plant runs uncontrolled.
    if (proxy > 0 && waitpid(proxy, &proxy_status, WNOHANG) == proxy) {
      failure = "sftc-can-proxy died (" + describe(proxy_status) + ")";
      proxy = -1;
      break;
    }
  }
  drain();
  if (!plant_done) stop_child(plant, plant_status);
  if (!ecu_done) stop_child(ecu, ecu_status);
  if (proxy > 0) {
    // After a whole run the proxy's exit status is its verdict (1: a frame it could not forward),
    // so it gets the time to give it: under ASan its exit (the leak check) can outlast the grace
    // by seconds on a loaded machine (3.5 s was seen to be too short with 2 cores busy).
    // The verdict comes through --verdict-fd first, so a proxy whose exit hangs after it is not
    // waited for.
    const bool whole = failure.empty() && plant_done;
    const std::uint64_t grace_ns = whole ? kProxyVerdictGrace_ns : kStopGrace_ns;
    char verdict = 0;
    const bool killed = stop_child(proxy, proxy_status, grace_ns, proxy_verdict.fds[0], &verdict);
    if (whole && verdict == '1') {
      failure = "sftc-can-proxy lost frames (a frame it could not forward)";
    } else if (whole && verdict == '0') {
      // Every frame forwarded, however its exit ended.
    } else if (whole && killed) {
      failure = "sftc-can-proxy did not exit within " + std::to_string(grace_ns / 1000000000U) +
                " s of SIGTERM: its verdict on lost frames is unknown";
    } else if (failure.empty() && (!WIFEXITED(proxy_status) || WEXITSTATUS(proxy_status) != 0)) {
      // It exits 1 when a frame could not be forwarded: a loss nobody injected.
      failure = "sftc-can-proxy lost frames (" + describe(proxy_status) + ")";
    }
  }
  drain();
  in_send_order.release_all(log_frame);
  if (in_send_order.late() > 0) {
    std::cerr << "sftc-sil: " << in_send_order.late() << " frames reached the bus recorder over "
              << kSendOrderWindow_us / 1000U
              << " ms after they were sent; bus.log has them at the time of the frame before\n";
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  try {
    log_file->commit();
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  if (recorder->counters().errors > 0) {  // transport rejects: say so, however the run ended
    std::cerr << "sftc-sil: the bus recorder rejected " << recorder->counters().errors
              << " datagrams";
    if (const auto* u = dynamic_cast<const hal::UdpCanPort*>(recorder.get()))
      std::cerr << " (" << u->rejects().foreign_session << " of another session)";
    std::cerr << "; none reached bus.log\n";
  }
  if (g_interrupted != 0) failure = "interrupted";
  if (failure.empty() && plant_done && (!WIFEXITED(plant_status) || WEXITSTATUS(plant_status) > 1))
    failure = plant_failure(plant_status);
  if (!failure.empty()) {
    std::cerr << "error: " << failure << "; children stopped\n";
    return 1;
  }
  if (recorder->counters().rx_dropped > 0) {
    std::cerr << "error: " << recorder->counters().rx_dropped
              << " datagrams (a frame each, or a burst of up to 4) were lost before reaching "
                 "bus.log (receive buffer overflow)\n";
    return 1;
  }
  if (request.realtime) {
    std::cerr << "sftc-sil: sensor frame -> command frame latency " << latency_us.summary() << "\n";
    try {
      write_whole_file(request.out_dir + "/bus_latency.json", [&](std::ostream& j) {
        j << "{\"sensor_to_command_us\": " << latency_us.json() << "}\n";
      });
    } catch (const std::runtime_error& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 1;
    }
  }
  // A row at a time (constant memory in the run's duration): the metrics and the caller's rows.
  std::ifstream trace(request.out_dir + "/trace.csv");
  TraceCsvReader reader(trace, request.out_dir + "/trace.csv");
  MetricsAccumulator metrics;
  TraceRow row;
  while (reader.next(row)) {
    metrics.add(row);
    if (request.on_row) request.on_row(row);
  }
  if (!reader.error().empty()) {
    std::cerr << "error: " << reader.error() << "\n";
    return 1;
  }
  result.metrics = metrics.result();
  result.rows = metrics.rows();
  result.finite = WEXITSTATUS(plant_status) == 0;
  return 0;
}

}  // namespace sftc::sil
