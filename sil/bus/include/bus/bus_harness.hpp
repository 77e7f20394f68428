#pragma once
// `sftc-sil run --bus udp:PORT|IFACE`: spawns sftc-ecu and sftc-plant on the bus, records every
// frame as a candump log, stops the children on failure or SIGINT, and returns the metrics of the
// plant's trace, read back a row at a time.
#include <functional>
#include <string>
#include <vector>

#include "experiment/simulation.hpp"

namespace sftc::sil {

struct BusRunRequest {
  std::string bus;                      ///< as given: udp:PORT or a SocketCAN interface
  std::vector<std::string> child_args;  ///< experiment options both children get
  std::string out_dir;
  bool realtime = false;  ///< both children on the wall clock (--mode realtime)
  /// Fault rules for sftc-can-proxy (bus/fault_injection.hpp); when given, the ECU sits on a
  /// second bus (udp:PORT+4, or the next vcan) behind the proxy, and bus.log is the plant's side.
  std::vector<std::string> inject;
  /// Each row of the plant's trace.csv as the harness reads it back after the run (in order, a
  /// row at a time; the harness keeps none: RunResult::trace stays empty).
  std::function<void(const TraceRow&)> on_row;
};

/// 0 and `result` filled on success; otherwise prints why and returns the exit code (1 a child
/// failed or the run was interrupted, 2 bus or usage error).
int run_over_bus(const BusRunRequest& request, RunResult& result);

}  // namespace sftc::sil
