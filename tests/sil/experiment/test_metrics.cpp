// Scenario metrics (experiment/metrics.hpp, README "Metrics"): RMS and peak per axis, recovery
// time.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "experiment/metrics.hpp"

namespace {

using sftc::sil::Metrics;
using sftc::sil::Recovery;
using sftc::sil::Trace;
using sftc::sil::TraceRow;

constexpr double kPi = 3.14159265358979323846;
constexpr int kRowsPerSecond = 1000;                 // trace rows every 1 ms
constexpr int kHeave = 16, kPitch = 18, kRoll = 20;  // x17, x19, x21 (0-based)
// Amplitudes per axis, all different so that a mixed-up column shows.
constexpr double kHeave_m = 0.02, kPitch_rad = 0.005, kRoll_rad = 0.007;
constexpr double kAccHeave = 1.5, kAccPitch = 3.0, kAccRoll = 9.0;
// Σ sin² over whole periods sampled uniformly is exactly N/2; double sums of 1000 terms: 1e-12.
constexpr double kRel = 1e-12;
// Recovery band = 10 % of the passive peak; with passive peaks of 1 the band is 0.1.
constexpr double kOutside = 1.0;   // deviation well outside the band
constexpr double kInside = 0.05;   // deviation well inside the band
constexpr double kSettle_s = 2.0;  // the synthetic step settles here
constexpr double kDuration_s = 5.0;

TraceRow row_at(int k) {
  TraceRow r;
  r.t_s = static_cast<double>(k) / kRowsPerSecond;
  return r;
}

/// One second of 1 Hz sines of the per-axis amplitudes on every metric column.
Trace sine_trace() {
  Trace trace;
  for (int k = 0; k < kRowsPerSecond; ++k) {
    TraceRow r = row_at(k);
    const double s = std::sin(2.0 * kPi * r.t_s);
    r.x[kHeave] = kHeave_m * s;
    r.x[kPitch] = kPitch_rad * s;
    r.x[kRoll] = kRoll_rad * s;
    r.body_accel = {kAccHeave * s, kAccPitch * s, kAccRoll * s};
    trace.push_back(r);
  }
  return trace;
}

/// A flat trace of kDuration_s.
Trace flat_trace() {
  Trace trace;
  for (int k = 0; k < static_cast<int>(kDuration_s * kRowsPerSecond); ++k)
    trace.push_back(row_at(k));
  return trace;
}

/// Against a flat nominal: heave deviates (kOutside) until kSettle_s then stays inside the band;
/// pitch is inside until kSettle_s and outside at the end; roll is inside throughout.
Trace synthetic_fault_run() {
  Trace trace = flat_trace();
  for (TraceRow& r : trace) {
    r.x[kHeave] = r.t_s < kSettle_s ? kOutside : kInside;
    r.x[kPitch] = r.t_s < kSettle_s ? kInside : -kOutside;
    r.x[kRoll] = -kInside;
  }
  return trace;
}

Metrics unit_passive_peaks() {
  Metrics m;
  m.heave.peak = 1.0;
  m.pitch.peak = 1.0;
  m.roll.peak = 1.0;
  return m;
}

}  // namespace

// Property: the RMS of A·sin over whole periods is A/√2 on every axis and acceleration.
TEST_CASE("Metrics RMS of a whole-period sine is its amplitude over sqrt 2", "[metrics]") {
  const Metrics m = sftc::sil::compute_metrics(sine_trace());
  CHECK(m.heave.rms == Approx(kHeave_m / std::sqrt(2.0)).epsilon(kRel));
  CHECK(m.pitch.rms == Approx(kPitch_rad / std::sqrt(2.0)).epsilon(kRel));
  CHECK(m.roll.rms == Approx(kRoll_rad / std::sqrt(2.0)).epsilon(kRel));
  CHECK(m.acc_heave.rms == Approx(kAccHeave / std::sqrt(2.0)).epsilon(kRel));
  CHECK(m.acc_pitch.rms == Approx(kAccPitch / std::sqrt(2.0)).epsilon(kRel));
  CHECK(m.acc_roll.rms == Approx(kAccRoll / std::sqrt(2.0)).epsilon(kRel));
}

// Property: the peak is max |value|; the 1 ms grid hits the crest of the 1 Hz sine at t = 0.25 s.
TEST_CASE("Metrics peak of a sine sampled on its crest is its amplitude", "[metrics]") {
  const Metrics m = sftc::sil::compute_metrics(sine_trace());
  CHECK(m.heave.peak == Approx(kHeave_m).epsilon(kRel));
  CHECK(m.pitch.peak == Approx(kPitch_rad).epsilon(kRel));
  CHECK(m.roll.peak == Approx(kRoll_rad).epsilon(kRel));
  CHECK(m.acc_heave.peak == Approx(kAccHeave).epsilon(kRel));
  CHECK(m.acc_pitch.peak == Approx(kAccPitch).epsilon(kRel));
  CHECK(m.acc_roll.peak == Approx(kAccRoll).epsilon(kRel));
}

// Property: the recovery time is the first sample time after which |y − y_nominal| stays within
// 10 % of the passive peak to the end: the settling time of a step deviation.
TEST_CASE("Metrics recovery time of a deviation that settles is its settling time", "[metrics]") {
  const Recovery r =
      sftc::sil::recovery_times(synthetic_fault_run(), flat_trace(), unit_passive_peaks());
  REQUIRE(r.heave.has_value());
  CHECK(*r.heave == Approx(kSettle_s).epsilon(kRel));
}

// Property: a run still outside the band at its last sample never recovers (empty).
TEST_CASE("Metrics recovery time is never when the end of the run is outside the band",
          "[metrics]") {
  const Recovery r =
      sftc::sil::recovery_times(synthetic_fault_run(), flat_trace(), unit_passive_peaks());
  CHECK_FALSE(r.pitch.has_value());
}

// Property: a run that is inside the band throughout has recovered from its first sample.
TEST_CASE("Metrics recovery time of a run always inside the band is its start", "[metrics]") {
  const Recovery r =
      sftc::sil::recovery_times(synthetic_fault_run(), flat_trace(), unit_passive_peaks());
  REQUIRE(r.roll.has_value());
  CHECK(*r.roll == 0.0);
}

// Property: recovery compares like with like: traces of different lengths are rejected.
TEST_CASE("Metrics recovery rejects run and nominal traces of different lengths", "[metrics]") {
  Trace shorter = flat_trace();
  shorter.pop_back();
  CHECK_THROWS_AS(sftc::sil::recovery_times(synthetic_fault_run(), shorter, unit_passive_peaks()),
                  std::invalid_argument);
}
