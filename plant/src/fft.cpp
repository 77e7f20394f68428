#include "plant/fft.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace sftc::plant {

void fft_in_place(std::vector<std::complex<double>>& data, bool inverse) {
  const std::size_t n = data.size();
  if (n == 0 || (n & (n - 1)) != 0) throw std::invalid_argument("fft: size must be a power of two");
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit-reversal permutation
    std::size_t bit = n >> 1U;
    for (; (j & bit) != 0; bit >>= 1U) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(data[i], data[j]);
  }
  // One table of N/2 twiddles, each from std::cos/std::sin (no recurrence drift).
  const double sign = inverse ? 1.0 : -1.0;
  const double kTwoPi = 6.283185307179586476925;
  std::vector<std::complex<double>> twiddle(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const double angle = sign * kTwoPi * static_cast<double>(k) / static_cast<double>(n);
    twiddle[k] = {std::cos(angle), std::sin(angle)};
  }
  for (std::size_t len = 2; len <= n; len <<= 1U) {
    const std::size_t half = len / 2;
    const std::size_t stride = n / len;
    for (std::size_t start = 0; start < n; start += len) {
      for (std::size_t k = 0; k < half; ++k) {
        // Written out: std::complex's operator* checks for NaN/inf (__muldc3), ~5x slower.
        const std::complex<double> w = twiddle[k * stride];
        const std::complex<double> v = data[start + k + half];
        const std::complex<double> t{w.real() * v.real() - w.imag() * v.imag(),
                                     w.real() * v.imag() + w.imag() * v.real()};
        data[start + k + half] = data[start + k] - t;
        data[start + k] += t;
      }
    }
  }
}

}  // namespace sftc::plant
