#pragma once
// The ECU app loop of the MCU port: the same firmware/app EcuApp and the same per-frame logic as
// the Linux sftc-ecu (sil/src/ecu_main.cpp): every received frame goes to EcuApp::on_frame, each
// good SYNC runs EcuApp::run_cycle for its step, the command goes out on the same port. Called once
// per tick (after the CAN RX interrupt has queued the frames).
#include <cstdint>

#include "app/ecu_app.hpp"
#include "hal/can_port.hpp"

namespace sftc::hal::cortex_m {

class EcuNode {
 public:
  EcuNode(const fw::ControllerParams& params, CanPort& port)
      : ecu_(params, fw::SupervisorConfig{}),
        port_(port),
        period_us_(static_cast<std::uint64_t>(params.period_s * 1e6F + 0.5F)) {}

  /// Drains the port; returns the control cycles run (1 per SYNC in lockstep).
  std::uint32_t service() {
    std::uint32_t cycles = 0;
    CanFrame frame;
    while (port_.receive(frame) == ErrorCode::kOk) {
      std::uint32_t step = 0;
      if (ecu_.on_frame(frame, step)) {
        ecu_.run_cycle(step, static_cast<std::uint64_t>(step) * period_us_, port_);
        ++cycles;
      }
    }
    return cycles;
  }

  const app::EcuApp& app() const { return ecu_; }

 private:
  app::EcuApp ecu_;
  CanPort& port_;
  std::uint64_t period_us_;
};

}  // namespace sftc::hal::cortex_m
