#include "plant/road_events.hpp"

#include <cmath>
#include <stdexcept>

namespace sftc::plant {
namespace {
constexpr double kPi = 3.14159265358979323846;

/// 0 → 1 over 0 ≤ u ≤ 1 with zero slope at both ends.
double half_cosine(double u) {
  return 0.5 * (1.0 - std::cos(kPi * u));
}
}  // namespace

double road_event_height_m(const RoadEvent& e, double x_m) {
  const double s = x_m - e.start_m;
  if (s <= 0.0) return 0.0;
  if (s >= e.length_m) return e.kind == RoadEventKind::kStep ? e.height_m : 0.0;
  const double u = s / e.length_m;
  switch (e.kind) {
    case RoadEventKind::kBump:
      return e.height_m * 0.5 * (1.0 - std::cos(2.0 * kPi * u));
    case RoadEventKind::kPothole:
      return -e.height_m * 0.5 * (1.0 - std::cos(2.0 * kPi * u));
    case RoadEventKind::kStep:
      return e.height_m * half_cosine(u);
    case RoadEventKind::kSpeedBump:
      if (u < 0.25) return e.height_m * half_cosine(4.0 * u);
      if (u > 0.75) return e.height_m * half_cosine(4.0 * (1.0 - u));
      return e.height_m;
  }
  return 0.0;
}

void validate_road_event(const RoadEvent& e) {
  if (!(std::isfinite(e.start_m) && e.start_m >= 0.0))
    throw std::invalid_argument("road event: start must be >= 0 m");
  if (!(e.height_m > 0.0 && e.height_m <= 0.5))
    throw std::invalid_argument("road event: height must be in (0, 0.5] m");
  if (!(e.length_m > 0.0 && e.length_m <= 100.0))
    throw std::invalid_argument("road event: length must be in (0, 100] m");
}

}  // namespace sftc::plant
