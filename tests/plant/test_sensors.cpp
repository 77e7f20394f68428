// The sensor emulation: off is the identity, noise has the stated spread, bias and delay do what
// they say, the same seed gives the same stream, and a sensor's bandwidth shapes its noise.
#include <catch2/catch.hpp>
#include <cmath>

#include "plant/sensors.hpp"

using namespace sftc;
using plant::Outputs;

namespace {
Outputs ramp(int k) {
  Outputs y;
  for (int i = 0; i < plant::kOutputs; ++i) y[i] = 1000.0 * i + k;
  return y;
}
constexpr double kPeriod = 1e-3;
}  // namespace

TEST_CASE("Sensors that are off read the true outputs exactly", "[sensors]") {
  // Property: an all-zero spec is not enabled and measure() returns y bit for bit.
  const plant::SensorSpec off;
  REQUIRE_FALSE(off.enabled());
  plant::SensorSpec lag_only;  // a sensor that only filters is a sensor too
  lag_only.channel[7].bandwidth_hz = 50.0;
  CHECK(lag_only.enabled());
  plant::SensorModel m(off, 7, kPeriod);
  for (int k = 0; k < 50; ++k) REQUIRE(m.measure(ramp(k)) == ramp(k));
}

TEST_CASE("White sensor noise has the configured standard deviation and zero mean", "[sensors]") {
  // Property: over 20 000 samples the sample std is within 3 % of noise_sigma, the mean within 4
  // σ/√n.
  plant::SensorSpec spec;
  spec.channel[7].noise_sigma = 3.3e-3;
  plant::SensorModel m(spec, 42, kPeriod);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const Outputs y = m.measure(Outputs::Zero());
    REQUIRE(y[6] == 0.0);  // other channels untouched
    sum += y[7];
    sum2 += y[7] * y[7];
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(sd / 3.3e-3 - 1.0) < 0.03);
  CHECK(std::abs(mean) < 4 * 3.3e-3 / std::sqrt(double(n)));
}

TEST_CASE("A band-limited sensor keeps its rms noise but correlates successive samples",
          "[sensors]") {
  // Property: with a 116 Hz filter at 1 kHz the rms stays noise_sigma (±5 %) and the lag-1
  // autocorrelation equals the filter pole exp(-2π·116·T) (±0.03); white noise has none.
  plant::SensorSpec spec;
  spec.channel[9] = {3.3e-3, 0, 0, 116.0};
  spec.channel[8] = {1e-4, 0, 0, 0.0};
  plant::SensorModel m(spec, 3, kPeriod);
  const int n = 40000;
  double s2 = 0, lag = 0, w2 = 0, wlag = 0, prev = 0, wprev = 0;
  for (int k = 0; k < n; ++k) {
    const Outputs y = m.measure(Outputs::Zero());
    s2 += y[9] * y[9];
    lag += y[9] * prev;
    w2 += y[8] * y[8];
    wlag += y[8] * wprev;
    prev = y[9];
    wprev = y[8];
  }
  CHECK(std::abs(std::sqrt(s2 / n) / 3.3e-3 - 1.0) < 0.05);
  CHECK(std::abs(lag / s2 - std::exp(-2 * M_PI * 116.0 * kPeriod)) < 0.03);
  CHECK(std::abs(wlag / w2) < 0.03);
}

TEST_CASE("Sensor bias offsets and sample delay shifts exactly", "[sensors]") {
  // Property: y_meas(k) = y_true(k − d) + b on that channel; before d samples exist, the first.
  plant::SensorSpec spec;
  spec.channel[0].bias = 5e3;
  spec.channel[4].delay_samples = 3;
  plant::SensorModel m(spec, 1, kPeriod);
  for (int k = 0; k < 20; ++k) {
    const Outputs y = m.measure(ramp(k));
    REQUIRE(y[0] == ramp(k)[0] + 5e3);
    REQUIRE(y[4] == ramp(k < 3 ? 0 : k - 3)[4]);
    REQUIRE(y[5] == ramp(k)[5]);
  }
}

TEST_CASE("The same seed gives the same noise and another seed a different one", "[sensors]") {
  // Property: measurement streams are a pure function of (spec, seed): reproducible runs.
  const plant::SensorSpec spec = plant::datasheet_sensors();
  plant::SensorModel a(spec, 9, kPeriod), b(spec, 9, kPeriod), c(spec, 10, kPeriod);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const Outputs ya = a.measure(ramp(k));
    REQUIRE(ya == b.measure(ramp(k)));
    differs = differs || ya != c.measure(ramp(k));
  }
  CHECK(differs);
}

TEST_CASE("Bad sensor settings are refused with the channel named", "[sensors]") {
  // Property: negative noise or an over-long delay throws and the message names the channel.
  plant::SensorSpec spec;
  spec.channel[3].noise_sigma = -1;
  REQUIRE_THROWS_WITH(plant::SensorModel(spec, 1, kPeriod), Catch::Contains("pressure_rl"));
  spec = {};
  spec.channel[6].delay_samples = plant::kMaxSensorDelaySamples + 1;
  REQUIRE_THROWS_WITH(plant::SensorModel(spec, 1, kPeriod), Catch::Contains("pitch"));
}
