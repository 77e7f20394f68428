#pragma once
// The one lockstep ECU loop (README "Lockstep"): every received frame goes to EcuApp::on_frame and
// each good SYNC(k) runs one control cycle for step k at k·period, answered on the same port. The
// plant owns time, so the ECU's clock is the SYNC step. sftc-ecu, the in-process bus run, replay's
// resimulation, the MCU image and the golden-vector tests all run the ECU through this.
#include <cstdint>

#include "app/ecu_app.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"

namespace sftc::app {

/// The control period in whole microseconds (float arithmetic: the MCU has no double FPU).
inline std::uint64_t period_us_of(const fw::ControllerParams& params) {
  return static_cast<std::uint64_t>(params.period_s * fw::to_real(1e6) + fw::to_real(0.5));
}

class LockstepEcu {
 public:
  LockstepEcu(EcuApp& ecu, std::uint64_t period_us) : ecu_(ecu), period_us_(period_us) {}

  /// Feeds one frame; when it is a good SYNC, runs that step's cycle (commands go to `out`).
  /// Returns true when a cycle ran.
  bool on_frame(const hal::CanFrame& frame, hal::CanPort& out) {
    std::uint32_t step = 0;
    if (!ecu_.on_frame(frame, step)) return false;
    ecu_.run_cycle(step, static_cast<std::uint64_t>(step) * period_us_, out);
    return true;
  }

  /// Drains `port`, answering on it; returns the control cycles run.
  std::uint32_t service(hal::CanPort& port) {
    std::uint32_t cycles = 0;
    hal::CanFrame frame;
    while (port.receive(frame) == hal::ErrorCode::kOk) {
      if (on_frame(frame, port)) ++cycles;
    }
    return cycles;
  }

  const EcuApp& app() const { return ecu_; }

 private:
  EcuApp& ecu_;
  std::uint64_t period_us_;
};

}  // namespace sftc::app
