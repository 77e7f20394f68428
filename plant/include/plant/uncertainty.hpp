#pragma once
// Seeded parameter uncertainty (model.md §8.3): every Table I parameter scaled by (1 + s·U(−1, 1)),
// s = 20 %, tyre stiffness 1 %. The controller keeps the nominal values.
#include <cstdint>

#include "vehicle/vehicle_params.hpp"

namespace sftc::plant {

struct UncertaintySpec {
  double spread = 0.20;       ///< relative half-width for every parameter but the tyre
  double tyre_spread = 0.01;  ///< relative half-width for k_u
};

/// Deterministic across platforms: SplitMix64 from `seed`, U = 2·(bits>>11)·2^−53 − 1, drawn in the
/// order M, I_xx, I_yy, a, b, c, d, then per corner fr, fl, rr, rl: m_u, k_s, c_s, k_u, then
/// A_p, P_s, α, β, γ, τ. The forward speed is not perturbed.
VehicleParams draw_uncertain(const VehicleParams& nominal, std::uint64_t seed,
                             const UncertaintySpec& spec = {});

}  // namespace sftc::plant
