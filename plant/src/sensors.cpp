#include "plant/sensors.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sftc::plant {
namespace {
constexpr double kTwoPi = 6.283185307179586476925;
// A seed of 0 in the scenario still gives a noise stream distinct from the vehicle draw's.
constexpr std::uint64_t kSensorStream = 0x5EB5'0A5E'D00D'F00DULL;
}  // namespace

bool SensorSpec::enabled() const {
  for (const auto& c : channel) {
    if (c.noise_sigma != 0 || c.bias != 0 || c.delay_samples != 0 || c.bandwidth_hz != 0)
      return true;
  }
  return false;
}

const std::array<const char*, kOutputs>& sensor_channel_names() {
  static constexpr std::array<const char*, kOutputs> names{
      "pressure_fr", "pressure_fl", "pressure_rr", "pressure_rl", "heave",
      "heave_rate",  "pitch",       "pitch_rate",  "roll",        "roll_rate"};
  return names;
}

SensorSpec datasheet_sensors() {
  SensorSpec s;
  for (int i = 0; i < 4; ++i) s.channel[static_cast<std::size_t>(i)].noise_sigma = 12.5e3;  // Pa
  s.channel[4] = {1e-4, 0, 0, 100.0};    // heave [m], ride-height sensors
  s.channel[5] = {1e-3, 0, 0, 116.0};    // heave rate [m/s], IMU accelerometer fused
  s.channel[6] = {1e-4, 0, 0, 100.0};    // pitch [rad], ride-height sensors
  s.channel[7] = {3.3e-3, 0, 0, 116.0};  // pitch rate [rad/s], IMU gyro
  s.channel[8] = {1e-4, 0, 0, 100.0};    // roll [rad]
  s.channel[9] = {3.3e-3, 0, 0, 116.0};  // roll rate [rad/s]
  return s;
}

SensorModel::SensorModel(const SensorSpec& spec, std::uint64_t seed, double sample_period_s)
    : spec_(spec), rng_state_(seed ^ kSensorStream) {
  for (std::size_t i = 0; i < spec.channel.size(); ++i) {
    const SensorChannel& c = spec.channel[i];
    if (!(c.noise_sigma >= 0) || !std::isfinite(c.noise_sigma) || !std::isfinite(c.bias) ||
        c.delay_samples > kMaxSensorDelaySamples || !(c.bandwidth_hz >= 0) ||
        !std::isfinite(c.bandwidth_hz)) {
      throw std::invalid_argument(std::string("sensor ") + sensor_channel_names()[i] +
                                  ": noise must be finite and >= 0, bias finite, delay <= " +
                                  std::to_string(kMaxSensorDelaySamples) +
                                  " samples, bandwidth finite and >= 0 Hz");
    }
    // Exact discretization of a first-order low-pass; AR(1) noise with unit variance needs
    // the input gain sqrt(1 - a^2).
    pole_[i] = c.bandwidth_hz > 0 ? std::exp(-kTwoPi * c.bandwidth_hz * sample_period_s) : 0.0;
    noise_gain_[i] = std::sqrt(1.0 - pole_[i] * pole_[i]);
  }
}

double SensorModel::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  auto next = [this] {  // SplitMix64 (Steele, Lea, Flood 2014)
    std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  };
  // u1 in (0, 1], u2 in [0, 1): 53-bit uniforms.
  const double u1 = (static_cast<double>(next() >> 11U) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(next() >> 11U) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

Outputs SensorModel::measure(const Outputs& y_true) {
  constexpr std::size_t kSlots = kMaxSensorDelaySamples + 1;
  history_[samples_ % kSlots] = y_true;
  Outputs y;
  for (std::size_t i = 0; i < spec_.channel.size(); ++i) {
    const SensorChannel& c = spec_.channel[i];
    // Before `delay` samples exist, the sensor reads the first one.
    const std::uint32_t back = c.delay_samples < samples_ ? c.delay_samples : samples_;
    const auto row = static_cast<Eigen::Index>(i);
    const double signal = history_[(samples_ - back) % kSlots][row];
    // Draw for every channel, noisy or not, so one channel's setting never shifts another's noise.
    const double white = gaussian();
    const double a = pole_[i];
    if (a == 0.0) {
      y[row] = signal + c.bias + c.noise_sigma * white;
      continue;
    }
    // The filters start settled: on the first signal sample and with noise at its stationary
    // spread.
    signal_state_[row] = samples_ == 0 ? signal : a * signal_state_[row] + (1.0 - a) * signal;
    noise_state_[row] = samples_ == 0 ? white : a * noise_state_[row] + noise_gain_[i] * white;
    y[row] = signal_state_[row] + c.bias + c.noise_sigma * noise_state_[row];
  }
  ++samples_;
  return y;
}

}  // namespace sftc::plant
