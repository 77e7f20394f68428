// ISO 8608 random roads (plant/road_iso8608.hpp): PSD, rms, classes, seeds, coherence, rear delay.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <vector>

#include "plant/fft.hpp"
#include "plant/road.hpp"

namespace {

using sftc::plant::Iso8608Options;
using sftc::plant::Road;
using sftc::plant::RoadOptions;
using sftc::plant::RoadType;

constexpr double kPi = 3.14159265358979323846;
constexpr double kGrid_m = 1.0 / 64.0;  // the table's grid: exact table values, one period
constexpr std::size_t kPeriodSamples = std::size_t{4096} * 64;
// The PSD is estimated off the grid (0.02 m), so it includes the linear interpolation's loss.
constexpr double kSample_m = 0.02;
constexpr std::size_t kPsdSamples = 204800;  // 4096 m
constexpr double kPeriod_m = 4096.0;
constexpr std::size_t kSegment = 32768;  // Welch: 655 m Hann segments, 50 % overlap
// Welch with a Hann window on an n^-2 spectrum (measured: within 3.2 % from 0.044 cycle/m up, +9.7
// % in the lowest octave, which the 4× denser octave below leaks into).
constexpr double kOctaveTolerance = 0.05;
constexpr double kLowestOctaveTolerance = 0.15;

RoadOptions iso_road(std::uint64_t seed) {
  RoadOptions r;
  r.type = RoadType::kIso8608;
  r.iso8608.seed = seed;
  r.fade_in_m = 0.0;
  r.iso8608.period_m = kPeriod_m;
  r.set_kinematics(20.0, 3.1);
  return r;
}

std::vector<double> right_track(const Road& road, double step_m, std::size_t samples) {
  std::vector<double> h(samples);
  for (std::size_t k = 0; k < h.size(); ++k) h[k] = road.right_m(static_cast<double>(k) * step_m);
  return h;
}

/// One-sided Welch PSD [m³] at bins k/(kSegment·Δx).
std::vector<double> welch_psd(const std::vector<double>& h) {
  std::vector<double> psd(kSegment / 2, 0.0);
  double window_power = 0.0;
  for (std::size_t m = 0; m < kSegment; ++m) {
    const double w = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(m) / kSegment));
    window_power += w * w;
  }
  int segments = 0;
  for (std::size_t start = 0; start + kSegment <= h.size(); start += kSegment / 2, ++segments) {
    std::vector<std::complex<double>> x(kSegment);
    for (std::size_t m = 0; m < kSegment; ++m) {
      const double w = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(m) / kSegment));
      x[m] = w * h[start + m];
    }
    sftc::plant::fft_in_place(x, false);
    for (std::size_t k = 1; k < kSegment / 2; ++k) {
      psd[k] += 2.0 * std::norm(x[k]) * kSample_m / window_power;
    }
  }
  for (double& p : psd) p /= segments;
  return psd;
}

}  // namespace

// Property: the Welch PSD of the generated track, integrated over each octave band from 0.022 to
// 2.83 cycle/m, matches ∫Gd(n) dn over that band within 5 % (15 % for 0.022-0.044).
TEST_CASE("ISO 8608 road PSD matches Gd(n) over octave bands of the band", "[road][iso8608]") {
  const Road road(iso_road(7));
  const std::vector<double> psd = welch_psd(right_track(road, kSample_m, kPsdSamples));
  const double dn = 1.0 / (kSegment * kSample_m);
  const Iso8608Options& o = road.options().iso8608;
  const double lowest = 2.0 * o.band_low_cpm;
  for (double lo = lowest; lo * 2.0 <= o.band_high_cpm * 1.0001; lo *= 2.0) {
    const double hi = 2.0 * lo;
    double estimated = 0.0;
    for (std::size_t k = 1; k < psd.size(); ++k) {
      const double n = static_cast<double>(k) * dn;
      if (n >= lo && n < hi) estimated += psd[k] * dn;
    }
    Iso8608Options band = o;
    band.band_low_cpm = lo;
    band.band_high_cpm = hi;
    INFO("octave " << lo << "-" << hi << " cycle/m");
    const double tolerance = lo < 2.0 * lowest ? kLowestOctaveTolerance : kOctaveTolerance;
    CHECK(estimated == Approx(sftc::plant::iso8608_variance_m2(band)).epsilon(tolerance));
  }
}

// Property: over one period the track's rms equals the closed form sqrt(Gd(n0)·n0²·(1/n_lo −
// 1/n_hi)) for w = 2 (bins hold ∫Gd over their cells exactly; 1e-9 is rounding).
TEST_CASE("ISO 8608 road rms over a period is the closed-form integral of Gd", "[road][iso8608]") {
  const Road road(iso_road(3));
  const std::vector<double> h = right_track(road, kGrid_m, kPeriodSamples);
  double sq = 0.0;
  for (double v : h) sq += v * v;
  const Iso8608Options& o = road.options().iso8608;
  const double closed_form =
      o.gd_n0_m3 * 0.1 * 0.1 * (1.0 / o.band_low_cpm - 1.0 / o.band_high_cpm);
  CHECK(std::sqrt(sq / static_cast<double>(h.size())) ==
        Approx(std::sqrt(closed_form)).epsilon(1e-9));
  CHECK(sftc::plant::iso8608_variance_m2(o) == Approx(closed_form).epsilon(1e-12));
}

// Property: the class geometric means are 16e-6 m³ for A, ×4 per class up to H; no class I.
TEST_CASE("ISO 8608 classes A to H have their geometric-mean Gd(n0)", "[road][iso8608]") {
  CHECK(*sftc::plant::iso8608_class_gd_n0('A') == Approx(16e-6));
  CHECK(*sftc::plant::iso8608_class_gd_n0('B') == Approx(64e-6));
  CHECK(*sftc::plant::iso8608_class_gd_n0('C') == Approx(256e-6));
  CHECK(*sftc::plant::iso8608_class_gd_n0('D') == Approx(1024e-6));
  CHECK(*sftc::plant::iso8608_class_gd_n0('H') == Approx(262144e-6));
  CHECK_FALSE(sftc::plant::iso8608_class_gd_n0('I').has_value());
}

// Property: a seed gives the same road every time; another seed another road.
TEST_CASE("ISO 8608 road is reproducible from its seed", "[road][iso8608]") {
  const Road a(iso_road(11)), b(iso_road(11)), c(iso_road(12));
  CHECK(a.left_m(123.456) == b.left_m(123.456));
  CHECK(a.right_m(77.7) == b.right_m(77.7));
  CHECK(a.left_m(123.456) != c.left_m(123.456));
}

// Property: coherent tracks differ in phase by at most π·n_hi/n_c per bin, so below n_c their
// correlation is at least cos(π·n_hi/n_c).
TEST_CASE("ISO 8608 coherent tracks are correlated at long wavelengths", "[road][iso8608]") {
  RoadOptions opts = iso_road(5);
  opts.iso8608.tracks = sftc::plant::TrackCoherence::kCoherent;
  opts.iso8608.band_high_cpm = 0.05;
  const Road road(opts);
  double lr = 0.0, ll = 0.0, rr = 0.0;
  for (std::size_t k = 0; k < kPeriodSamples; ++k) {
    const double x = static_cast<double>(k) * kGrid_m;
    lr += road.left_m(x) * road.right_m(x);
    ll += road.left_m(x) * road.left_m(x);
    rr += road.right_m(x) * road.right_m(x);
  }
  CHECK(lr / std::sqrt(ll * rr) >= std::cos(kPi * 0.05 / opts.iso8608.coherence_cutoff_cpm));
}

// Property: on a distance road the rear wheels see the front heights delayed by wheelbase/speed,
// and the front right wheel sees the right track at x = v·t.
TEST_CASE("ISO 8608 road rear wheels see the front delayed by the wheelbase over the speed",
          "[road][iso8608]") {
  const Road road(iso_road(2));
  constexpr double kT_s = 3.37;
  const double delay = 3.1 / 20.0;
  const Eigen::Vector4d now = road.heights(kT_s);
  const Eigen::Vector4d earlier = road.heights(kT_s - delay);
  CHECK(now[2] == earlier[0]);
  CHECK(now[3] == earlier[1]);
  CHECK(now[0] == road.right_m(20.0 * kT_s));
  CHECK(now[2] == Approx(road.right_m(20.0 * kT_s - 3.1)).margin(1e-12));
  CHECK(road.options().rear_delay_s == Approx(delay));
}

// Property: the fade-in starts the road at zero height and reaches the full table at fade_in_m.
TEST_CASE("ISO 8608 road fades in from zero", "[road][iso8608]") {
  RoadOptions faded = iso_road(4);
  faded.fade_in_m = 10.0;
  const Road road(faded), full(iso_road(4));
  CHECK(road.heights(0.0) == Eigen::Vector4d::Zero());
  CHECK(std::abs(road.right_m(0.5)) < std::abs(full.right_m(0.5)));
  CHECK(road.right_m(10.5) == full.right_m(10.5));
}
