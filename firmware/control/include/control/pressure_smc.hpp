#pragma once
// Baseline pressure loop for the comparison "SMC of [18]" (Chamseddine & Noura): a first-order
// sliding mode on the pressure error with Ṗ_d feed-forward, ū = Ṗ_d + K·sat(e/Φ), inverted through
// the valve flow function. It ignores the spool lag, as a relative-degree-one design does.
#include "control/controller_params.hpp"
#include "control/corner_loop.hpp"

namespace sftc::fw {

class PressureSmc {
 public:
  PressureSmc() = default;
  PressureSmc(const PressureSmcGains& gains, const ValveModel& valve)
      : gains_(gains), valve_(valve) {}
  SpoolCommand step(const CornerSignals& in) const;

 private:
  PressureSmcGains gains_{};
  ValveModel valve_{};
};

}  // namespace sftc::fw
