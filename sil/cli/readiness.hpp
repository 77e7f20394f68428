#pragma once
// The child's side of the harness's readiness handshake (bus/bus_harness.cpp): `--ready-fd N`
// names an inherited pipe the process writes one byte to once its bus endpoint is bound;
// `--go-fd N` (the plant only) names one it waits on before its first frame, so the lockstep run
// starts only when every peer listens. Without the options a process starts at once, as by hand.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdint>

#include "hal/linux/realtime.hpp"

namespace sftc::sil {

inline void add_ready_option(CLI::App& app, int& ready_fd) {
  app.add_option("--ready-fd", ready_fd,
                 "write one byte to this inherited descriptor once the bus endpoint is bound "
                 "(the harness's readiness handshake; -1: none)");
}

/// Says "bound" to the harness, once; a harness that is gone is not an error here (the child
/// dies with it).
inline void signal_ready(int& ready_fd) {
  if (ready_fd < 0) return;
  const char byte = 'R';
  while (write(ready_fd, &byte, 1) < 0 && errno == EINTR) {
  }
  close(ready_fd);
  ready_fd = -1;
}

/// Waits for the harness's go byte: true to start, false on EOF (the harness is gone), a signal
/// or `timeout_ms`.
inline bool wait_for_go(int go_fd, std::uint64_t timeout_ms,
                        const volatile std::sig_atomic_t* stop) {
  if (go_fd < 0) return true;
  const std::uint64_t until = hal::rt::monotonic_ns() + timeout_ms * 1000000ULL;
  bool go = false;
  if (hal::rt::wait_readable_until_ns(go_fd, until, stop)) {
    char byte = 0;
    ssize_t n = 0;
    while ((n = read(go_fd, &byte, 1)) < 0 && errno == EINTR) {
    }
    go = n == 1;
  }
  close(go_fd);
  return go;
}

}  // namespace sftc::sil
