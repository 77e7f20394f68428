#pragma once
// A random road from the ISO 8608 displacement PSD Gd(n) = Gd(n0)·(n/n0)^−w (n0 = 0.1 cycle/m).
//
// Generator (documented so that any platform can reproduce it):
// - a period of L = N·Δx (N = the power of two ≥ period_m/spacing_m), bins n_k = k/L, k = 1…N/2−1;
// - amplitude A_k = sqrt(2·∫Gd dn) over the bin's cell [n_k − 1/2L, n_k + 1/2L] ∩ band, so the
//   variance is exactly ∫Gd over the band (closed form for w = 2: Gd(n0)·n0²·(1/n_lo − 1/n_hi));
// - phases from SplitMix64(seed): for k ascending, two draws u_left then u_right, each
//   (next() >> 11)·2^−53 ∈ [0, 1); φ_left = 2π·u_left;
//   independent tracks: φ_right = 2π·u_right; coherent tracks: φ_right = φ_left + a(n)·(2u_right −
//   1) with a(n) = π·min(1, n/n_c), so the left-right coherence |E e^{jΔφ}| = sin a/a falls from 1
//   at long wavelengths to 0 for n ≥ n_c (default n_c = 1/3 cycle/m, about one 3 m track width);
// - h(x_m) = Σ_k A_k cos(2π n_k x_m + φ_k) on the grid x_m = m·Δx by one inverse FFT (both tracks
// in
//   one complex transform), periodic, read by linear interpolation (TrackTable).
// The draws are bit-exact everywhere; heights agree across platforms to the rounding of libm's
// cos/sin (~1e-16 relative).
#include <cstdint>
#include <optional>

#include "plant/road_track.hpp"

namespace sftc::plant {

enum class TrackCoherence : std::uint8_t { kIndependent, kCoherent };

struct Iso8608Options {
  double gd_n0_m3 = 256e-6;     ///< Gd(n0) [m³]; class C by default (iso8608_class_gd_n0)
  double waviness = 2.0;        ///< w
  double band_low_cpm = 0.011;  ///< n_lo [cycle/m]
  double band_high_cpm = 2.83;  ///< n_hi [cycle/m]
  std::uint64_t seed = 1;
  TrackCoherence tracks = TrackCoherence::kIndependent;
  double coherence_cutoff_cpm = 1.0 / 3.0;  ///< n_c of the coherent model
  /// Table grid Δx (15.6 mm): linear interpolation between samples attenuates the PSD by at most
  /// 1.3 % at 2.83 cycle/m ((sin πnΔx / πnΔx)⁴) and costs a 32768-point FFT for 512 m (~5 ms).
  double spacing_m = 1.0 / 64.0;
  double period_m = 512.0;  ///< the road repeats after this distance (rounded up)
};

inline constexpr double kIso8608ReferenceCpm = 0.1;  ///< n0

/// Geometric mean Gd(n0) [m³] of ISO 8608 class 'A'…'H' (A 16e-6, ×4 per class); nullopt otherwise.
std::optional<double> iso8608_class_gd_n0(char road_class);
/// ∫ Gd(n) dn over [n_lo, n_hi] [m²]: the profile's variance.
double iso8608_variance_m2(const Iso8608Options& options);
/// Gd(n) [m³] at n [cycle/m].
double iso8608_psd_m3(const Iso8608Options& options, double n_cpm);
/// The two tracks, periodic. std::invalid_argument for a band, spacing or Gd out of range.
TrackTable generate_iso8608(const Iso8608Options& options);

}  // namespace sftc::plant
