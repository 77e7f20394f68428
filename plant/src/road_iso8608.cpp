#include "plant/road_iso8608.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "plant/fft.hpp"

namespace sftc::plant {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The same generator as the uncertainty draws (plant/src/uncertainty.cpp), as a uniform on [0, 1).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  double unit() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    z ^= z >> 31U;
    return static_cast<double>(z >> 11U) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

/// ∫ n^−w dn from lo to hi.
double power_law_integral(double w, double lo, double hi) {
  if (std::abs(w - 1.0) < 1e-12) return std::log(hi / lo);
  return (std::pow(hi, 1.0 - w) - std::pow(lo, 1.0 - w)) / (1.0 - w);
}

double band_integral(const Iso8608Options& o, double lo, double hi) {
  lo = std::max(lo, o.band_low_cpm);
  hi = std::min(hi, o.band_high_cpm);
  if (hi <= lo) return 0.0;
  return o.gd_n0_m3 * std::pow(kIso8608ReferenceCpm, o.waviness) *
         power_law_integral(o.waviness, lo, hi);
}

void validate(const Iso8608Options& o) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("iso8608 road: " + what);
  };
  if (!(o.gd_n0_m3 > 0.0)) fail("Gd(n0) must be > 0 m^3");
  if (!(o.waviness > 0.0 && o.waviness < 10.0)) fail("waviness must be in (0, 10)");
  if (!(o.band_low_cpm > 0.0 && o.band_high_cpm > o.band_low_cpm))
    fail("band must satisfy 0 < n_lo < n_hi");
  if (!(o.spacing_m > 0.0) || o.band_high_cpm * o.spacing_m > 0.25)
    fail("spacing must be > 0 and at most a quarter of the shortest wavelength");
  if (!(o.period_m * o.band_low_cpm >= 1.0 &&
        o.period_m / o.spacing_m <= static_cast<double>(1 << 24)))
    fail("period must hold the longest wavelength and at most 2^24 samples");
  if (!(o.coherence_cutoff_cpm > 0.0)) fail("coherence cutoff must be > 0 cycle/m");
}

}  // namespace

std::optional<double> iso8608_class_gd_n0(char road_class) {
  if (road_class < 'A' || road_class > 'H') return std::nullopt;
  return 16e-6 * std::pow(4.0, road_class - 'A');
}

double iso8608_variance_m2(const Iso8608Options& options) {
  return band_integral(options, options.band_low_cpm, options.band_high_cpm);
}

double iso8608_psd_m3(const Iso8608Options& options, double n_cpm) {
  return options.gd_n0_m3 * std::pow(n_cpm / kIso8608ReferenceCpm, -options.waviness);
}

TrackTable generate_iso8608(const Iso8608Options& o) {
  validate(o);
  std::size_t n = 1;
  while (static_cast<double>(n) * o.spacing_m < o.period_m) n <<= 1U;
  const double length_m = static_cast<double>(n) * o.spacing_m;
  const double dn = 1.0 / length_m;
  // Two-sided spectrum Z = X_left + j·X_right of two real signals: one inverse FFT gives
  // h_left + j·h_right.
  std::vector<std::complex<double>> z(n, {0.0, 0.0});
  SplitMix64 rng(o.seed);
  const std::complex<double> j{0.0, 1.0};
  for (std::size_t k = 1; k < n / 2; ++k) {
    const double nk = static_cast<double>(k) * dn;
    const double u_left = rng.unit();
    const double u_right = rng.unit();
    const double amplitude = std::sqrt(2.0 * band_integral(o, nk - 0.5 * dn, nk + 0.5 * dn));
    if (amplitude == 0.0) continue;
    const double phase_left = 2.0 * kPi * u_left;
    double phase_right = 2.0 * kPi * u_right;
    if (o.tracks == TrackCoherence::kCoherent) {
      phase_right =
          phase_left + kPi * std::min(1.0, nk / o.coherence_cutoff_cpm) * (2.0 * u_right - 1.0);
    }
    const std::complex<double> left = 0.5 * std::polar(amplitude, phase_left);
    const std::complex<double> right = 0.5 * std::polar(amplitude, phase_right);
    z[k] += left + j * right;
    z[n - k] += std::conj(left) + j * std::conj(right);
  }
  fft_in_place(z, true);
  TrackTable table;
  table.spacing_m = o.spacing_m;
  table.periodic = true;
  table.left_m.resize(n);
  table.right_m.resize(n);
  for (std::size_t m = 0; m < n; ++m) {
    table.left_m[m] = z[m].real();
    table.right_m[m] = z[m].imag();
  }
  return table;
}

}  // namespace sftc::plant
