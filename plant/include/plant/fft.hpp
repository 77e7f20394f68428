#pragma once
// Radix-2 complex FFT, in place, double precision: the ISO 8608 road synthesis and the PSD checks.
#include <complex>
#include <vector>

namespace sftc::plant {

/// X_k = Σ_m x_m·e^{∓j2πkm/N} (− forward, + inverse), unnormalised both ways. N must be a power of
/// two (std::invalid_argument otherwise).
void fft_in_place(std::vector<std::complex<double>>& data, bool inverse);

}  // namespace sftc::plant
