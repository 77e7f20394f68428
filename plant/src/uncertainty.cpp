#include "plant/uncertainty.hpp"

namespace sftc::plant {
namespace {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  /// Uniform on [−1, 1).
  double symmetric() { return 2.0 * static_cast<double>(next() >> 11U) * 0x1.0p-53 - 1.0; }

 private:
  std::uint64_t state_;
};

}  // namespace

VehicleParams draw_uncertain(const VehicleParams& nominal, std::uint64_t seed,
                             const UncertaintySpec& spec) {
  SplitMix64 rng(seed);
  VehicleParams p = nominal;
  const auto scale = [&](double& v, double spread) { v *= 1.0 + spread * rng.symmetric(); };
  for (double* v : {&p.body_mass_kg, &p.roll_inertia_kgm2, &p.pitch_inertia_kgm2, &p.cg_to_front_m,
                    &p.cg_to_rear_m, &p.cg_to_right_m, &p.cg_to_left_m}) {
    scale(*v, spec.spread);
  }
  for (std::size_t i = 0; i < kCorners; ++i) {
    scale(p.unsprung_mass_kg[i], spec.spread);
    scale(p.spring_n_per_m[i], spec.spread);
    scale(p.damper_ns_per_m[i], spec.spread);
    scale(p.tyre_n_per_m[i], spec.tyre_spread);
  }
  for (double* v : {&p.piston_area_m2, &p.supply_pressure_pa, &p.alpha_n_per_m5, &p.beta_per_s,
                    &p.gamma_flow, &p.spool_tau_s}) {
    scale(*v, spec.spread);
  }
  return p;
}

}  // namespace sftc::plant
