#include "plant/road.hpp"

#include <cmath>

namespace sftc::plant {

double Road::front_right(double t_s) const {
  if (t_s < 0.0) return 0.0;
  const double w = options_.omega_scale;
  return 0.01 * std::sin(2.0 * w * t_s) + 0.005 * std::sin(10.0 * w * t_s) +
         0.02 * std::sin(0.2 * w * t_s);
}

double Road::front_left(double t_s) const {
  if (t_s < 0.0) return 0.0;
  const double w = options_.omega_scale;
  return 0.015 * std::sin(2.0 * w * t_s) + 0.009 * std::sin(11.0 * w * t_s) +
         0.02 * std::sin(0.2 * w * t_s);
}

Eigen::Vector4d Road::heights(double t_s) const {
  if (!options_.enabled) return Eigen::Vector4d::Zero();
  const double t_rear = t_s - options_.rear_delay_s;
  return {front_right(t_s), front_left(t_s), front_right(t_rear), front_left(t_rear)};
}

}  // namespace sftc::plant
