#include "plant/fault_schedule.hpp"

#include <algorithm>

namespace sftc::plant {

PiecewiseLinear::PiecewiseLinear(std::vector<std::pair<double, double>> knots)
    : knots_(std::move(knots)) {
  std::stable_sort(knots_.begin(), knots_.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
}

double PiecewiseLinear::operator()(double t_s) const {
  if (knots_.empty()) return 1.0;
  if (t_s < knots_.front().first) return knots_.front().second;
  // Last knot with time <= t: at a jump the later of two equal-time knots wins.
  const auto next = std::upper_bound(knots_.begin(), knots_.end(), t_s,
                                     [](double t, const auto& k) { return t < k.first; });
  if (next == knots_.end()) return knots_.back().second;
  const auto& k1 = *next;
  const auto& k0 = *(next - 1);
  const double span = k1.first - k0.first;
  return k0.second + (k1.second - k0.second) * (t_s - k0.first) / span;
}

Eigen::Vector4d FaultSchedule::rho(double t_s) const {
  Eigen::Vector4d r;
  for (std::size_t i = 0; i < 4; ++i) r[static_cast<Eigen::Index>(i)] = rho_[i](t_s);
  return r;
}

bool FaultSchedule::any_fault() const {
  return std::any_of(rho_.begin(), rho_.end(), [](const PiecewiseLinear& f) {
    return std::any_of(f.knots().begin(), f.knots().end(),
                       [](const auto& k) { return k.second != 1.0; });
  });
}

FaultSchedule FaultSchedule::dead_corner(std::size_t corner) {
  std::array<PiecewiseLinear, 4> rho{};
  rho.at(corner) = PiecewiseLinear({{0.0, 0.0}});
  return FaultSchedule(rho);
}

FaultSchedule FaultSchedule::synchronous() {
  return FaultSchedule({
      PiecewiseLinear({{1.0, 1.0}, {2.0, 0.1}, {3.0, 1.0}}),  // fr: 1 → 0.1 → 1
      PiecewiseLinear(
          {{1.0, 1.0}, {2.0, 0.0}, {3.0, 0.0}, {3.0, 1.0}}),  // fl: ramp to 0, jump back at 3
      PiecewiseLinear({{2.0, 1.0}, {3.0, 0.5}, {4.0, 1.0}}),  // rr: 1 → 0.5 → 1
      PiecewiseLinear({{2.0, 1.0}, {2.0, 0.0}, {4.0, 0.0}, {4.0, 1.0}}),  // rl: dead on [2, 4)
  });
}

}  // namespace sftc::plant
