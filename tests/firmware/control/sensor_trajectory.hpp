#pragma once
// A realistic measured-output trajectory y(t) for controller tests: body heave, pitch and roll at
// their passive frequencies (1.44, 1.87, 3.9 Hz, model.md §6) with consistent rates, and actuator
// pressures carrying a slow component plus the 47 Hz locked-strut mode (model.md §9b).
#include <cmath>

#include "control/controller.hpp"

namespace sftc::test {

inline fw::SensorSample sine_sensor_sample(double t_s) {
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
  constexpr double kHeave_m = 0.01, kHeaveHz = 1.44;
  constexpr double kPitch_rad = 0.005, kPitchHz = 1.87;
  constexpr double kRoll_rad = 0.006, kRollHz = 3.9;
  constexpr double kSlowPressure_pa = 2e6, kSlowHz = 1.5;
  constexpr double kModePressure_pa = 3e5, kModeHz = 47.0;
  const auto wave = [t_s](double amplitude, double hz, double phase) {
    return amplitude * std::sin(kTwoPi * hz * t_s + phase);
  };
  const auto rate = [t_s](double amplitude, double hz, double phase) {
    return amplitude * kTwoPi * hz * std::cos(kTwoPi * hz * t_s + phase);
  };
  fw::SensorSample y;
  for (int i = 0; i < 4; ++i) {
    const double phase = static_cast<double>(i);
    y.pressure_pa[i] = static_cast<fw::Real>(wave(kSlowPressure_pa, kSlowHz, phase) +
                                             wave(kModePressure_pa, kModeHz, 0.5 * phase));
  }
  y.pose = fw::Vec3(static_cast<fw::Real>(wave(kHeave_m, kHeaveHz, 0.0)),
                    static_cast<fw::Real>(wave(kPitch_rad, kPitchHz, 0.3)),
                    static_cast<fw::Real>(wave(kRoll_rad, kRollHz, 0.7)));
  y.rate = fw::Vec3(static_cast<fw::Real>(rate(kHeave_m, kHeaveHz, 0.0)),
                    static_cast<fw::Real>(rate(kPitch_rad, kPitchHz, 0.3)),
                    static_cast<fw::Real>(rate(kRoll_rad, kRollHz, 0.7)));
  return y;
}

/// Sample time of control period k in µs at period_s.
inline std::uint64_t sample_time_us(long k, double period_s) {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * period_s * 1e6));
}

}  // namespace sftc::test
