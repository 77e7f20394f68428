#pragma once
// The 22-state full-car model with four electrohydraulic actuators (model.md §3), double precision,
// classical RK4 on t_n = n·h. Heights from static equilibrium, x(0) = 0.
#include <Eigen/Core>
#include <cstdint>

#include "vehicle/vehicle_params.hpp"
#include "plant/road.hpp"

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

struct PlantOptions {
  double step_s = 1e-4;      ///< RK4 step h
  bool reverse_flow = true;  ///< literal law; false = sqrt(max(P_s − sgn(x_v)P, 0)) as in S5
};

class Plant {
 public:
  Plant(const VehicleParams& vehicle, const RoadOptions& road, const PlantOptions& options = {});

  /// ẋ at (x, t) with applied valve input u (= ρ·u_cmd, held) and road heights z_r.
  State derivative(const State& x, const Eigen::Vector4d& u_applied_m,
                   const Eigen::Vector4d& road_m) const;
  /// One RK4 step from t_n to t_{n+1}; the road is evaluated at every stage time.
  void step(const Eigen::Vector4d& u_applied_m);

  double time_s() const { return static_cast<double>(steps_) * options_.step_s; }
  std::int64_t steps() const { return steps_; }
  const State& state() const { return x_; }
  void set_state(const State& x) { x_ = x; }
  Outputs outputs() const;
  /// Body accelerations [z̈, θ̈, φ̈] at the current state, time and last applied input.
  Eigen::Vector3d body_acceleration() const;

  const VehicleParams& vehicle() const { return vehicle_; }
  const Road& road() const { return road_; }
  const PlantOptions& options() const { return options_; }

 private:
  VehicleParams vehicle_;
  Road road_;
  PlantOptions options_;
  State x_ = State::Zero();
  Eigen::Vector4d last_u_ = Eigen::Vector4d::Zero();
  std::int64_t steps_ = 0;
  Eigen::Vector4d cached_road_ = Eigen::Vector4d::Zero();
  std::int64_t cached_road_step_ = -1;  ///< step index whose start time cached_road_ belongs to
};

}  // namespace sftc::plant
