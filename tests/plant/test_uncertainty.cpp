// Seeded parameter uncertainty (model.md §8.3; plant/uncertainty.hpp): uniform ±20 %, tyre ±1 %.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "plant/uncertainty.hpp"

namespace {

using sftc::kCorners;
using sftc::kNominalVehicle;
using sftc::VehicleParams;

constexpr double kSpread = 0.20;      // every Table I parameter but the tyre
constexpr double kTyreSpread = 0.01;  // tyre stiffness k_u
constexpr std::uint64_t kSeeds = 1000;
// (1 + s·U)·p / p − 1 is s·U up to two roundings: allow 1e-12 relative beyond the spread.
constexpr double kRoundingRel = 1e-12;
// Over 1000 uniform draws the largest |U| is ≥ 0.95 except with probability 0.95^1000 ≈ 5e-23:
// the spread is really used, not just respected.
constexpr double kReachedFraction = 0.95;

struct Parameter {
  double nominal;
  double drawn;
  double spread;
};

/// Every perturbed parameter of VehicleParams with its nominal value, its draw and its spread.
std::vector<Parameter> perturbed_parameters(const VehicleParams& n, const VehicleParams& d) {
  std::vector<Parameter> p{
      {n.body_mass_kg, d.body_mass_kg, kSpread},
      {n.roll_inertia_kgm2, d.roll_inertia_kgm2, kSpread},
      {n.pitch_inertia_kgm2, d.pitch_inertia_kgm2, kSpread},
      {n.cg_to_front_m, d.cg_to_front_m, kSpread},
      {n.cg_to_rear_m, d.cg_to_rear_m, kSpread},
      {n.cg_to_right_m, d.cg_to_right_m, kSpread},
      {n.cg_to_left_m, d.cg_to_left_m, kSpread},
      {n.piston_area_m2, d.piston_area_m2, kSpread},
      {n.supply_pressure_pa, d.supply_pressure_pa, kSpread},
      {n.alpha_n_per_m5, d.alpha_n_per_m5, kSpread},
      {n.beta_per_s, d.beta_per_s, kSpread},
      {n.gamma_flow, d.gamma_flow, kSpread},
      {n.spool_tau_s, d.spool_tau_s, kSpread},
  };
  for (std::size_t i = 0; i < kCorners; ++i) {
    p.push_back({n.unsprung_mass_kg[i], d.unsprung_mass_kg[i], kSpread});
    p.push_back({n.spring_n_per_m[i], d.spring_n_per_m[i], kSpread});
    p.push_back({n.damper_ns_per_m[i], d.damper_ns_per_m[i], kSpread});
    p.push_back({n.tyre_n_per_m[i], d.tyre_n_per_m[i], kTyreSpread});
  }
  return p;
}

double relative_change(const Parameter& p) {
  return p.drawn / p.nominal - 1.0;
}

}  // namespace

// Property: the draw is a pure function of the seed: the same seed gives a bit-identical vehicle.
TEST_CASE("Uncertainty draw is identical for the same seed", "[uncertainty]") {
  constexpr std::uint64_t kSeed = 42;
  const VehicleParams a = sftc::plant::draw_uncertain(kNominalVehicle, kSeed);
  const VehicleParams b = sftc::plant::draw_uncertain(kNominalVehicle, kSeed);
  for (const Parameter& p : perturbed_parameters(a, b)) CHECK(p.nominal == p.drawn);
}

// Property: different seeds give different vehicles — every perturbed parameter differs.
TEST_CASE("Uncertainty draws differ between seeds", "[uncertainty]") {
  const VehicleParams a = sftc::plant::draw_uncertain(kNominalVehicle, 1);
  const VehicleParams b = sftc::plant::draw_uncertain(kNominalVehicle, 2);
  for (const Parameter& p : perturbed_parameters(a, b)) CHECK(p.nominal != p.drawn);
}

// Property: over 1000 seeds every parameter stays within ±20 % of nominal (tyre ±1 %), and the
// extremes come close to the bound.
TEST_CASE("Uncertainty keeps every parameter within 20 percent and the tyre within 1 percent",
          "[uncertainty]") {
  const std::size_t count = perturbed_parameters(kNominalVehicle, kNominalVehicle).size();
  std::vector<double> largest(count, 0.0);
  bool within = true;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const auto params =
        perturbed_parameters(kNominalVehicle, sftc::plant::draw_uncertain(kNominalVehicle, seed));
    for (std::size_t j = 0; j < count; ++j) {
      const double change = std::abs(relative_change(params[j]));
      within = within && change <= params[j].spread * (1.0 + kRoundingRel);
      largest[j] = std::max(largest[j], change / params[j].spread);
    }
  }
  CHECK(within);
  for (const double reached : largest) CHECK(reached >= kReachedFraction);
}

// Property: the documented SplitMix64 sequence (U = 2·(bits>>11)·2⁻⁵³ − 1, draw order M, …, k_u
// of fr is the 11th draw, τ the 29th) is reproduced exactly — values computed independently in
// Python from the header's description.
TEST_CASE("Uncertainty draw for seed 1 reproduces the documented SplitMix64 sequence",
          "[uncertainty]") {
  const VehicleParams d = sftc::plant::draw_uncertain(kNominalVehicle, 1);
  CHECK(d.body_mass_kg == 1539.9369451033685);
  CHECK(d.tyre_n_per_m[0] == 189635.74024239086);
  CHECK(d.spool_tau_s == 0.027249977008958114);
}
