#pragma once
// Road heights under the four tyres (model.md §8.1).
#include <Eigen/Core>

namespace sftc::plant {

struct RoadOptions {
  bool enabled = true;
  /// Angular-frequency scale of the paper's sines: π (default; the PDF lost it) or 1 (literal
  /// text).
  double omega_scale = 3.14159265358979323846;
  double rear_delay_s = 0.0;  ///< τ_c = (a+b)/v_c; set from the vehicle
};

class Road {
 public:
  explicit Road(const RoadOptions& options) : options_(options) {}
  /// Heights [m] at (fr, fl, rr, rl); zero before t = 0 (and before τ_c at the rear).
  Eigen::Vector4d heights(double t_s) const;
  const RoadOptions& options() const { return options_; }

 private:
  double front_right(double t_s) const;
  double front_left(double t_s) const;
  RoadOptions options_;
};

}  // namespace sftc::plant
