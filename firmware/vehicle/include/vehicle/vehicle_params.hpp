#pragma once
// The one nominal parameter set of the vehicle and its actuators (model.md §6).
// The plant draws its uncertain "true" vehicle from it; the controller keeps these nominal values.
#include <array>
#include <cstddef>
#include <cstdint>

namespace sftc {

/// Corner order used everywhere (model.md §2): front-right, front-left, rear-right, rear-left.
enum class Corner : std::uint8_t { kFr = 0, kFl = 1, kRr = 2, kRl = 3 };
inline constexpr std::size_t kCorners = 4;
inline constexpr std::array<const char*, kCorners> kCornerNames{"fr", "fl", "rr", "rl"};

/// The spool-valve time constant of the paper's default experiment [s] (model.md §6: τ = 1/30 s).
inline constexpr double kDefaultSpoolTau_s = 1.0 / 30.0;

/// Standard gravity [m/s²]: the static tyre loads.
inline constexpr double kGravity_mps2 = 9.80665;

template <typename T>
using PerCorner = std::array<T, kCorners>;

struct VehicleParams {
  double body_mass_kg;                 ///< M
  double roll_inertia_kgm2;            ///< I_xx (roll φ)
  double pitch_inertia_kgm2;           ///< I_yy (pitch θ)
  double cg_to_front_m;                ///< a
  double cg_to_rear_m;                 ///< b
  double cg_to_right_m;                ///< c
  double cg_to_left_m;                 ///< d
  PerCorner<double> unsprung_mass_kg;  ///< m_u
  PerCorner<double> spring_n_per_m;    ///< k_s
  PerCorner<double> damper_ns_per_m;   ///< c_s
  PerCorner<double> tyre_n_per_m;      ///< k_u (no tyre damping in the paper's model)
  double piston_area_m2;               ///< A_p (= S of the Appendix)
  double supply_pressure_pa;           ///< P_s
  double alpha_n_per_m5;               ///< α, hydraulic stiffness coefficient
  double beta_per_s;                   ///< β, leakage
  double gamma_flow;                   ///< γ [N/(m^{5/2} kg^{1/2})], valve flow gain
  double spool_tau_s;                  ///< τ, spool-valve time constant

  /// Pitch lever arm of each corner: +a front, −b rear (model.md §2).
  constexpr double lever_x_m(std::size_t i) const { return i < 2 ? cg_to_front_m : -cg_to_rear_m; }
  /// Roll lever arm: −c right, +d left (positive roll raises the left side).
  constexpr double lever_y_m(std::size_t i) const {
    return (i % 2 == 0) ? -cg_to_right_m : cg_to_left_m;
  }
  /// a + b. The rear wheels see the front road delayed by the wheelbase over the forward speed,
  /// which is the road's (plant::RoadOptions::speed_mps), not the vehicle's.
  constexpr double wheelbase_m() const { return cg_to_front_m + cg_to_rear_m; }
  /// Static tyre load of corner i [N]: the body's weight shared front/rear by the lever arms and
  /// right/left by the track halves (the equilibrium model.md's states are deviations from), plus
  /// the wheel's, times standard gravity. The plant and the ride law's tyre-load estimate both.
  constexpr double static_tyre_load_n(std::size_t i) const {
    const double front = cg_to_rear_m / (cg_to_front_m + cg_to_rear_m);
    const double right = cg_to_left_m / (cg_to_right_m + cg_to_left_m);
    const double axle = i < 2 ? front : 1.0 - front;
    const double side = i % 2 == 0 ? right : 1.0 - right;
    return (body_mass_kg * axle * side + unsprung_mass_kg[i]) * kGravity_mps2;
  }
};

/// model.md §6 (sources S1, S2, S4, S5). c = d = 1.5 m follows S1 (flagged there as a wide track).
inline constexpr VehicleParams kNominalVehicle{1500.0,
                                               460.0,
                                               2160.0,
                                               1.4,
                                               1.7,
                                               1.5,
                                               1.5,
                                               {59.0, 59.0, 59.0, 59.0},
                                               {35000.0, 35000.0, 38000.0, 38000.0},
                                               {1000.0, 1000.0, 1100.0, 1100.0},
                                               {190000.0, 190000.0, 190000.0, 190000.0},
                                               3.35e-4,
                                               10342500.0,
                                               4.515e13,
                                               1.0,
                                               1.545e9,
                                               kDefaultSpoolTau_s};

}  // namespace sftc
