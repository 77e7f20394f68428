#pragma once
// Actuator effectiveness ρ_j(t) ∈ [0, 1] per corner (model.md §8.4): applied input = ρ_j·u_j.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace sftc::plant {

/// Piecewise-linear function of time through (t, value) knots; constant before the first and after
/// the last knot. Two knots at the same time make a jump; at the jump time the later value holds.
class PiecewiseLinear {
 public:
  PiecewiseLinear() = default;
  explicit PiecewiseLinear(std::vector<std::pair<double, double>> knots);
  double operator()(double t_s) const;
  const std::vector<std::pair<double, double>>& knots() const { return knots_; }

 private:
  std::vector<std::pair<double, double>> knots_;  // sorted by time; empty means 1
};

class FaultSchedule {
 public:
  FaultSchedule() = default;  ///< all corners healthy
  explicit FaultSchedule(std::array<PiecewiseLinear, 4> rho) : rho_(std::move(rho)) {}
  Eigen::Vector4d rho(double t_s) const;
  bool any_fault() const;

  static FaultSchedule healthy() { return {}; }
  /// One actuator receives zero input for the whole run (Figs 12-14).
  static FaultSchedule dead_corner(std::size_t corner);
  /// The synchronous schedule of model.md §8.4.
  static FaultSchedule synchronous();

 private:
  std::array<PiecewiseLinear, 4> rho_{};
};

}  // namespace sftc::plant
