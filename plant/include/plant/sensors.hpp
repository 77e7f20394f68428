#pragma once
// The plant's sensors, not just its states: each measured output y_i is read as
//   y_meas(t_k) = F_i[ y_true(t_{k - delay_i}) ] + bias_i + F_i[ white noise ] scaled to noise_i
//   rms,
// F_i the sensor's own first-order low-pass at bandwidth_i (none when 0: white noise, raw signal).
// One draw per channel per control sample, from a seeded generator (reproducible on any platform:
// SplitMix64 and Box–Muller, no std:: distributions). Off (all zeros) by default.
#include <array>
#include <cstdint>

#include "plant/plant.hpp"

namespace sftc::plant {

struct SensorChannel {
  double noise_sigma = 0;           ///< white-noise standard deviation [channel unit, SI]
  double bias = 0;                  ///< constant offset [channel unit, SI]
  std::uint32_t delay_samples = 0;  ///< whole control samples of transport delay
  double bandwidth_hz = 0;          ///< the sensor's low-pass corner (signal and noise); 0 = none
};

inline constexpr std::uint32_t kMaxSensorDelaySamples = 16;

/// One channel per measured output, in y's order: pressures fr, fl, rr, rl [Pa]; heave z [m],
/// heave rate [m/s]; pitch [rad], pitch rate [rad/s]; roll [rad], roll rate [rad/s].
struct SensorSpec {
  std::array<SensorChannel, kOutputs> channel{};
  bool enabled() const;
};

/// Channel names as scenario files spell them (pressure_fr ... roll_rate), in y's order.
const std::array<const char*, kOutputs>& sensor_channel_names();

/// Noise levels of a production sensor set (README "Sensor emulation" has the derivation):
/// pressure transducer 0–25 MPa, 0.05 % FS noise → 12.5 kPa, white (response < 1 ms);
/// ride-height sensors → heave 0.1 mm, pitch and roll 0.1 mrad, 100 Hz; IMU gyro (BMI088:
/// 0.014 °/s/√Hz, 116 Hz filter) → 3.3 mrad/s; heave rate from the fused accelerometer → 1 mm/s,
/// 116 Hz. No bias, no delay.
SensorSpec datasheet_sensors();

class SensorModel {
 public:
  /// `sample_period_s`: the control period the measurements are taken at (the filters' step).
  SensorModel(const SensorSpec& spec, std::uint64_t seed, double sample_period_s);
  /// The measurement of this control sample (call once per sample, in order).
  Outputs measure(const Outputs& y_true);

 private:
  double gaussian();

  SensorSpec spec_;
  std::uint64_t rng_state_;
  double spare_ = 0;
  bool has_spare_ = false;
  std::array<Outputs, kMaxSensorDelaySamples + 1> history_{};
  std::uint32_t samples_ = 0;
  std::array<double, kOutputs> pole_{};  ///< first-order filter pole per channel (0: no filter)
  std::array<double, kOutputs> noise_gain_{};  ///< keeps the filtered noise at noise_sigma rms
  Outputs signal_state_ = Outputs::Zero();
  Outputs noise_state_ = Outputs::Zero();
};

}  // namespace sftc::plant
