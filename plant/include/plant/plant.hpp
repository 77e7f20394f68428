#pragma once
// The 22-state full-car model with four electrohydraulic actuators (model.md §3), double precision,
// classical RK4 on t_n = n·h. Heights from static equilibrium, x(0) = 0.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>

#include "plant/road.hpp"
#include "plant/road_samples.hpp"
#include "vehicle/vehicle_params.hpp"

namespace sftc::plant {

inline constexpr int kStates = 22;
inline constexpr int kOutputs = 10;
using State = Eigen::Matrix<double, kStates, 1>;
/// y = [P_fr, P_fl, P_rr, P_rl, z, ż, θ, θ̇, φ, φ̇] (model.md §2).
using Outputs = Eigen::Matrix<double, kOutputs, 1>;

/// State indices, 0-based (x1 is index 0).
namespace ix {
constexpr int wheel_height(int corner) {
  return 4 * corner;
}
constexpr int wheel_velocity(int corner) {
  return 4 * corner + 1;
}
constexpr int pressure(int corner) {
  return 4 * corner + 2;
}
constexpr int spool(int corner) {
  return 4 * corner + 3;
}
constexpr int kHeave = 16, kHeaveRate = 17, kPitch = 18, kPitchRate = 19, kRoll = 20,
              kRollRate = 21;
}  // namespace ix

/// A rubber bump stop at each end of the strut's stroke: beyond |z_s − z_u| > travel_limit_m the
/// strut adds stiffness_n_per_m·(|z_s − z_u| − travel_limit_m), piecewise linear. The defaults are
/// [CHOSEN]: ±80 mm of travel from the static position (the short end of the 80-100 mm of real
/// struts, ride-evaluation.md) and 5e5 N/m, ~14× k_s: stiff enough to stop the body within ~2 cm at
/// the mass of a corner (375 kg at 1 m/s: 2.7 cm), soft enough for the 0.1 ms RK4 step (the
/// wheel mode rises from ~10 Hz to ~18 Hz on the stop; the locked strut is 10× stiffer).
struct BumpStopOptions {
  bool enabled = false;
  double travel_limit_m = 0.08;
  double stiffness_n_per_m = 5e5;
};

/// A bypass valve per actuator: an orifice across the piston (chamber 1 <-> chamber 2), hardware
/// the paper's car does not have. Open, it leaks the load pressure through a laminar conductance
/// G_b: Ṗ gains −α·G_b·P (model.md §3's pressure equation with Q_b = G_b·P). The strut is then
/// k_s ∥ c_s ∥ (k_h = αA_p² in series with c_b = A_p²/G_b): below the Maxwell corner k_h/c_b the
/// actuator is a damper c_b, and the strut is the conventional car's spring and damper plus c_b,
/// so the conventional car is the limit G_b → ∞ and a bypass is as good as its port is large.
/// The bypass pole λ_b = α·G_b is far faster than the 0.1 ms step (h·λ_b = 9.1 nominal), so
/// while a bypass is open the plant integrates that linear term exactly (an exponential RK4,
/// Plant::step_with_open_bypass) and any G_b is stable. The default G_b = 2·10⁻⁹ m³/(s·Pa)
/// (120 L/min at 1 MPa: a sharp-edged orifice of ≈ 9 mm at C_d = 0.7) makes c_b = 56 N·s/m, 5.6 %
/// of the front c_s and 5.2 % of the rear, k_h/c_b = 91 000 rad/s = 14.5 kHz. Off: the paper's
/// plant (no bypass, a command is ignored).
struct BypassOptions {
  bool enabled = false;
  double conductance_m3_per_s_pa = 2.0e-9;  ///< G_b
  /// The plant's own fallback when commands stop (held `hold` periods, then): true opens the
  /// bypasses with the spools closed (a normally-open valve, de-energised); false closes the
  /// spools only (the paper's car, the struts lock). Without a bypass both are closed spools.
  bool open_on_timeout = true;
};

/// The bypass state of each corner (fr, fl, rr, rl): true = open.
using BypassState = std::array<bool, 4>;

using ::sftc::kGravity_mps2;  // the static tyre loads (vehicle_params.hpp)

struct PlantOptions {
  double step_s = 1e-4;      ///< RK4 step h
  bool reverse_flow = true;  ///< literal law; false = sqrt(max(P_s − sgn(x_v)P, 0)) as in S5
  /// The conventional car: actuators removed, springs and dampers only. The actuator force is zero
  /// whatever the valve command, pressure and spool stay frozen at their initial values.
  bool actuators_removed = false;
  BumpStopOptions bump_stop{};
  /// The tyre cannot pull on the road: the total tyre force F_static + k_u·(z_r − z_u) is clipped
  /// at 0 (the wheel flies, loaded by its static share only). Off: the paper's linear tyre.
  bool tyre_lift_off = false;
  BypassOptions bypass{};
};

/// Per-corner quantities of the current state (fr, fl, rr, rl), for the ride criteria.
struct CornerSignals {
  Eigen::Vector4d tyre_force_n;  ///< total, F_static + k_u·(z_r − z_u) (≥ 0 with lift-off)
  Eigen::Vector4d static_tyre_load_n;  ///< F_static
  Eigen::Vector4d deflection_m;        ///< z_s − z_u (+ extension), from static
  Eigen::Vector4d valve_flow_m3ps;     ///< Q = (γ/α)·x_v·f(P) (zero with actuators removed)
  Eigen::Vector4d actuator_force_n;    ///< A_p·P (zero with actuators removed)
};

class Plant {
 public:
  Plant(const VehicleParams& vehicle, const RoadOptions& road, const PlantOptions& options = {});
  /// The same plant on a road sampled once for several (RoadSamples): it reads the heights found
  /// there instead of evaluating them and puts there those it evaluates, bit-identical either
  /// way. std::invalid_argument if the samples' step is not options.step_s.
  Plant(const VehicleParams& vehicle, std::shared_ptr<RoadSamples> road,
        const PlantOptions& options = {});

  /// ẋ at (x, t) with applied valve input u (= ρ·u_cmd, held) and road heights z_r.
  State derivative(const State& x, const Eigen::Vector4d& u_applied_m,
                   const Eigen::Vector4d& road_m) const;
  /// One RK4 step from t_n to t_{n+1}; the road is evaluated at every stage time.
  void step(const Eigen::Vector4d& u_applied_m);
  /// a.step(u_a) and b.step(u_b), the two plants' stages interleaved (about 1.3× the steps per
  /// second of one after the other on a latency-bound core); each plant's bits are its own step's.
  friend void step_side_by_side(Plant& a, const Eigen::Vector4d& u_a, Plant& b,
                                const Eigen::Vector4d& u_b);
  /// The bypass valves from now on (held until changed); ignored unless options().bypass.enabled.
  void set_bypass_open(const BypassState& open) { bypass_open_ = open; }
  const BypassState& bypass_open() const { return bypass_open_; }

  double time_s() const { return static_cast<double>(steps_) * options_.step_s; }
  std::int64_t steps() const { return steps_; }
  const State& state() const { return x_; }
  void set_state(const State& x) { x_ = x; }
  Outputs outputs() const;
  /// Body accelerations [z̈, θ̈, φ̈] at the current state, time and last applied input.
  Eigen::Vector3d body_acceleration() const;
  /// The same with the road heights now given (road_now_m(): evaluated once for several).
  Eigen::Vector3d body_acceleration(const Eigen::Vector4d& road_now_m) const;
  /// The road heights under the tyres at the current time: the last step's end heights when they
  /// were evaluated at this very double (t_n + h equals (n+1)·h for about 3 steps in 4).
  Eigen::Vector4d road_now_m() const {
    const double t = time_s();
    return cached_road_step_ == steps_ && cached_road_t_s_ == t ? cached_road_ : road_.heights(t);
  }
  /// Tyre forces, strut deflections, flows at the current state and time.
  CornerSignals corner_signals() const { return corner_signals(road_now_m()); }
  CornerSignals corner_signals(const Eigen::Vector4d& road_now_m) const;
  /// Static tyre load per corner: the body's share by lever arms plus the wheel, times g.
  const Eigen::Vector4d& static_tyre_load_n() const { return static_load_n_; }
  /// Entries into bump-stop contact per corner since construction (zero when the stop is off).
  const std::array<std::int64_t, 4>& bump_stop_contacts() const { return contacts_; }

  const VehicleParams& vehicle() const { return vehicle_; }
  const Road& road() const { return road_; }
  const PlantOptions& options() const { return options_; }

 private:
  void init();  ///< the constructors' common part: static loads, per-run products
  double strut_deflection_m(const State& x, int corner) const;
  void count_bump_stop_contacts();
  bool bypass_leaking() const;
  /// The road heights of one step's stages: at t_n, t_n + h/2 and t_n + h.
  struct StageRoads {
    Eigen::Vector4d start_m, half_m, end_m;
  };
  StageRoads stage_roads();  ///< non-const: it may put the heights into the shared samples
  void end_step(const Eigen::Vector4d& u, const StageRoads& roads);  ///< the step's bookkeeping
  /// The classic RK4 step of N plants without an open bypass, stage by stage across them.
  template <std::size_t N>
  static void step_lanes(const std::array<Plant*, N>& plants,
                         const std::array<const Eigen::Vector4d*, N>& u);
  /// One step while a bypass is open: ETDRK4 (Cox & Matthews 2002) with the linear part the
  /// bypass leak −α·G_b·P of the open corners' pressures, integrated exactly; every other state
  /// sees the classic RK4 weights (the scheme reduces to RK4 where the linear part is zero).
  State step_with_open_bypass(const Eigen::Vector4d& u, const Eigen::Vector4d& r0,
                              const Eigen::Vector4d& r_half, const Eigen::Vector4d& r1) const;

  VehicleParams vehicle_;
  Road road_;
  PlantOptions options_;
  std::shared_ptr<RoadSamples> samples_;  ///< null: the plant evaluates road_ itself
  State x_ = State::Zero();
  Eigen::Vector4d last_u_ = Eigen::Vector4d::Zero();
  BypassState bypass_open_{};
  std::int64_t steps_ = 0;
  Eigen::Vector4d cached_road_ = Eigen::Vector4d::Zero();
  std::int64_t cached_road_step_ = -1;  ///< step index whose start time cached_road_ belongs to
  double cached_road_t_s_ = 0.0;        ///< the time cached_road_ was evaluated at (t_n + h)
  Eigen::Vector4d static_load_n_ = Eigen::Vector4d::Zero();
  double alpha_area_ = 0.0;    ///< α·A_p, per run
  double alpha_bypass_ = 0.0;  ///< α·G_b, per run
  /// The vehicle's per-corner constants as lanes, for derivative()'s corners side by side.
  struct CornerArrays {
    Eigen::Array4d lever_x_m, lever_y_m, spring_n_per_m, damper_ns_per_m, tyre_n_per_m,
        unsprung_mass_kg;
  } corner_{};
  std::array<std::int64_t, 4> contacts_{};
  std::array<bool, 4> in_contact_{};
  /// ETDRK4 coefficients of the bypass pole z = −α·G_b·h (constant per plant): e^z, e^{z/2},
  /// h·(e^{z/2} − 1)/z and h·f1..f3(z).
  struct ExponentialWeights {
    double e = 1.0, e_half = 1.0, q = 0.0, f1 = 0.0, f2 = 0.0, f3 = 0.0;
  };
  ExponentialWeights bypass_weights_{};
};

void step_side_by_side(Plant& a, const Eigen::Vector4d& u_a, Plant& b, const Eigen::Vector4d& u_b);

}  // namespace sftc::plant
