#pragma once
// How a target's Controller outputs compare with one golden reference, over a whole run.
//
// Two references (tests/target/host): `golden` is the host's product build, where Eigen
// vectorizes the fixed-size products with SSE and so sums in a different order than the scalar
// Cortex-M code; `golden-scalar` is the same inputs through the firmware built for the host with
// EIGEN_DONT_VECTORIZE, i.e. the same float operations in the same order as on the target. The
// target must equal the scalar reference bit for bit, and the SSE one within kSpoolTolerance_m.
//
// kSpoolTolerance_m = 1 µm: the command goes on the bus quantized to the DBC's 5 µm spool LSB and
// the spool travel is ±10 mm, so 1 µm (1e-4 of the travel, 1/5 LSB) is below anything the valve
// can be told; the reassociated sums differ by float rounding only (measured max ≈ 0.16 µm over
// synchronous-faults, from 1e-7 relative differences that the integrators and adaptive gains
// carry).
#include <cstdint>
#include <cstring>

#include "control/controller.hpp"
#include "golden_format.hpp"

namespace sftc::target {

// One VALVE_CMD LSB (5 µm), as the aarch64 NEON check: with the APID gain ceiling of 1× (issue 11)
// the SSE build's rounding reaches 3.4 µm at one period of 5001 (was ≤ 0.16 µm with 2.08×); the
// bit-exact comparison with the scalar host reference is the golden property and is unchanged.
inline constexpr float kSpoolTolerance_m = 5e-6F;

inline std::uint32_t float_bits(float v) {
  std::uint32_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

struct GoldenComparison {
  std::uint32_t records = 0;
  std::uint32_t spool_bitexact = 0;  ///< periods whose 4 spool commands are bit-identical
  std::uint32_t pref_bitexact = 0;
  std::uint32_t rho_bitexact = 0;
  std::uint32_t flags_equal = 0;
  std::uint32_t spool_within_tolerance = 0;
  float max_spool_abs_m = 0.0F;
  std::uint32_t first_spool_mismatch = 0xFFFFFFFFU;

  void add(std::uint32_t k, const fw::ControlOutput& out, const golden::Record& r) {
    bool spool = true, pref = true, rho = true, tol = true;
    for (Eigen::Index i = 0; i < 4; ++i) {
      const auto c = static_cast<std::size_t>(i);
      spool = spool && float_bits(out.spool_cmd_m[i]) == float_bits(r.spool_cmd_m[c]);
      pref = pref && float_bits(out.pressure_ref_pa[i]) == float_bits(r.pressure_ref_pa[c]);
      rho = rho && float_bits(out.effectiveness[i]) == float_bits(r.rho_hat[c]);
      const float d = out.spool_cmd_m[i] > r.spool_cmd_m[c] ? out.spool_cmd_m[i] - r.spool_cmd_m[c]
                                                            : r.spool_cmd_m[c] - out.spool_cmd_m[i];
      if (d > max_spool_abs_m) max_spool_abs_m = d;
      tol = tol && d <= kSpoolTolerance_m;
    }
    ++records;
    spool_bitexact += spool ? 1U : 0U;
    pref_bitexact += pref ? 1U : 0U;
    rho_bitexact += rho ? 1U : 0U;
    flags_equal += out.flags == r.flags ? 1U : 0U;
    spool_within_tolerance += tol ? 1U : 0U;
    if (!spool && first_spool_mismatch == 0xFFFFFFFFU) first_spool_mismatch = k;
  }
  bool all_bitexact() const {
    return spool_bitexact == records && pref_bitexact == records && rho_bitexact == records &&
           flags_equal == records;
  }
  bool all_within_tolerance() const {
    return spool_within_tolerance == records && flags_equal == records;
  }
};

}  // namespace sftc::target
