// Playback timing benchmark, the receiving side: joins a bus (udp:PORT or a SocketCAN interface)
// before `sftc-replay play LOG --bus ...` starts, timestamps every arriving frame (the port's
// kernel receive time on CLOCK_MONOTONIC), and compares the arrivals with the log:
//   offset_k = (arrival_k − arrival_0) − (log_k − log_0) / speed,  error_k = |offset_k −
//   median(offset)|
// for the k-th frame of the log (the same frames in the same order; checked): the constant part is
// the bus latency, the rest is timing error. Prints median, p99 and max of error_k. Exit 0 when
// every frame arrived in order, 1 otherwise, 2 usage error.
#include <poll.h>
#include <sys/socket.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "canlog/can_log.hpp"
#include "hal/linux/bus_factory.hpp"

using namespace sftc;

namespace {
int run(int argc, char** argv) {
  CLI::App app{
      "sftc_bench_playback: receive a playback on the bus and measure its timing against the log"};
  std::string log_path, bus_text;
  double speed = 1.0, timeout_s = 5.0;
  std::string ready_file;
  app.add_option("LOG", log_path, "the log being played")->required();
  app.add_option("--bus", bus_text, "udp:PORT or a SocketCAN interface")->required();
  app.add_option("--speed", speed, "the player's --speed");
  app.add_option("--idle-timeout", timeout_s,
                 "stop after this long without a frame [s] (default 5)");
  app.add_option("--ready-file", ready_file, "touch this file once the port is open");
  CLI11_PARSE(app, argc, argv);

  std::vector<sil::LoggedFrame> log;
  std::string error;
  if (!sil::read_can_log(log_path, log, error)) {
    std::cerr << error << "\n";
    return 2;
  }
  std::vector<const sil::LoggedFrame*> expected;
  for (const auto& f : log) {
    if (!f.frame.error && !f.frame.rtr) expected.push_back(&f);
  }
  const auto bus = hal::parse_bus_argument(bus_text, error);
  if (!bus) {
    std::cerr << error << "\n";
    return 2;
  }
  auto port = hal::open_bus_port(*bus, {}, error);
  if (!port) {
    std::cerr << error << "\n";
    return 2;
  }
  // A deep receive buffer: the benchmark must not lose frames while it is not scheduled.
  const int rcvbuf = 8 << 20;
  setsockopt(port->read_fd(), SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf);
  if (!ready_file.empty()) std::fclose(std::fopen(ready_file.c_str(), "w"));

  std::vector<std::uint64_t> arrival_us;
  arrival_us.reserve(expected.size());
  std::size_t mismatched = 0;
  pollfd pfd{port->read_fd(), POLLIN, 0};
  while (arrival_us.size() < expected.size()) {
    if (poll(&pfd, 1, static_cast<int>(timeout_s * 1000)) <= 0) break;
    hal::CanFrame f;
    while (port->receive(f) == hal::ErrorCode::kOk) {
      const std::size_t k = arrival_us.size();
      if (k >= expected.size()) break;
      const hal::CanFrame& e = expected[k]->frame;
      if (f.id != e.id || f.len != e.len ||
          !std::equal(f.data.begin(), f.data.begin() + f.len, e.data.begin())) {
        ++mismatched;
      }
      arrival_us.push_back(f.timestamp_us);
    }
  }
  if (arrival_us.empty()) {
    std::cerr << "sftc_bench_playback: no frame arrived\n";
    return 1;
  }
  // offset_k = arrival_k - log_k / speed; a constant offset is the bus latency, not a timing
  // error: the error is each offset's distance from their median (robust to a late first frame).
  std::vector<double> offset_us;
  offset_us.reserve(arrival_us.size());
  const double log0 = static_cast<double>(expected[0]->time_ns) * 1e-3;
  for (std::size_t k = 0; k < arrival_us.size(); ++k) {
    const double want = (static_cast<double>(expected[k]->time_ns) * 1e-3 - log0) / speed;
    offset_us.push_back(static_cast<double>(arrival_us[k] - arrival_us[0]) - want);
  }
  std::vector<double> sorted = offset_us;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double median_offset = sorted[sorted.size() / 2];
  std::vector<double> err_us;
  err_us.reserve(offset_us.size());
  for (const double o : offset_us) err_us.push_back(std::fabs(o - median_offset));
  std::sort(err_us.begin(), err_us.end());
  const auto q = [&](double p) {
    return err_us[std::min(err_us.size() - 1, static_cast<std::size_t>(std::ceil(
                                                  p * static_cast<double>(err_us.size()))) -
                                                  (p > 0 ? 1 : 0))];
  };
  std::printf(
      "bench_playback: %zu of %zu frames arrived (%zu out of order or different); arrival timing "
      "error vs the "
      "log (around the median latency): median %.1f us, p99 %.1f us, max %.1f us\n",
      arrival_us.size(), expected.size(), mismatched, q(0.5), q(0.99), err_us.back());
  return arrival_us.size() == expected.size() && mismatched == 0 ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // the command-line layer: nothing escapes main
    std::cerr << "sftc_bench_playback: " << e.what() << "\n";
    return 1;
  }
}
