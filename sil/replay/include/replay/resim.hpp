#pragma once
// sftc-replay resim: the firmware ECU application (app::EcuApp) re-run on a recorded log. The
// log's frames are fed in the log's order (the order its recorder received them) exactly as
// sftc-ecu's loop feeds what its port receives: every data frame except the ECU's own VALVE_CMD and
// ECU_STATUS (a port does not deliver its own frames; error and remote frames never reach the app),
// and one run_cycle per good SYNC with now = step · period (lockstep). The frames it sends go to a
// capturing port and are compared with the logged ones, the n-th produced VALVE_CMD with the n-th
// logged one (same for ECU_STATUS), signal by signal in physical units of the DBC.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/ecu_app.hpp"
#include "canlog/candump_log.hpp"
#include "control/controller_params.hpp"

namespace sftc::replay {

struct ResimOptions {
  double tolerance_lsb = 0;  ///< default tolerance, in steps of each signal's resolution
  std::map<std::string, double> tolerance_abs;  ///< per signal name, physical units (overrides)
  std::string iface;                            ///< only frames of this interface ("" = all)
};

struct SignalDeviation {
  std::string message, signal, unit;
  double scale = 1;                          ///< resolution [unit per raw step]
  double tolerance = 0;                      ///< physical
  double max_abs = 0;                        ///< max |resim − log|, physical
  double time_of_max_s = 0;                  ///< log time of it (since the log's earliest frame)
  std::optional<double> first_divergence_s;  ///< first non-zero deviation
  std::optional<double> first_beyond_s;      ///< first deviation beyond the tolerance
};

struct ResimReport {
  std::size_t frames_in_log = 0;
  std::size_t fed = 0;            ///< frames handed to EcuApp::on_frame
  std::size_t not_delivered = 0;  ///< error/remote frames (a port never delivers them)
  std::size_t cycles = 0;         ///< run_cycle calls (good SYNC frames)
  std::size_t logged_commands = 0, produced_commands = 0;
  std::size_t logged_status = 0, produced_status = 0;
  std::size_t compared = 0, identical = 0;  ///< frame pairs compared / byte-equal
  std::vector<SignalDeviation> signals;  ///< VALVE_CMD then ECU_STATUS signals, DBC order (no CRC)
  std::optional<double> first_divergence_s;
  std::string first_divergence;     ///< what diverged first (signal name or frame count)
  std::string count_mismatch;       ///< non-empty when frame counts differ
  std::size_t length_mismatch = 0;  ///< logged ECU frames of another length than the DBC's
  double log_span_s = 0;            ///< last − first log time
  app::EcuCounters ecu{};
  bool bit_identical() const {
    return count_mismatch.empty() && length_mismatch == 0 && compared == identical;
  }
  bool beyond_tolerance() const;
};

/// The same, one frame at a time (sftc-replay resim streams the log through it): memory does not
/// grow with the log, only with how far the logged and resimulated frames of a message drift
/// apart (bounded). Times are from t0_ns, by default the first frame's time.
class Resimulation {
 public:
  Resimulation(const fw::ControllerParams& params, const ResimOptions& options,
               std::optional<std::uint64_t> t0_ns = std::nullopt);
  ~Resimulation();
  Resimulation(const Resimulation&) = delete;
  Resimulation& operator=(const Resimulation&) = delete;
  void feed(const sil::LoggedFrame& frame);
  ResimReport finish();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// A whole log in memory (times from its earliest frame).
ResimReport resimulate(const std::vector<sil::LoggedFrame>& log, const fw::ControllerParams& params,
                       const ResimOptions& options);

/// Human-readable report (the table sftc-replay resim prints).
std::string format_report(const ResimReport& report, const std::string& log_name);
/// The same as JSON.
std::string report_json(const ResimReport& report, const std::string& log_name);

}  // namespace sftc::replay
