#pragma once
// Discrete road events over distance s from their start (reference/ride-evaluation.md "Roads"):
// - kBump:      h·(1 − cos(2πs/L))/2 on 0 ≤ s ≤ L (the industry's cosine bump);
// - kPothole:   the same, downwards (−h);
// - kStep:      a curb smoothed by a half-cosine ramp, h·(1 − cos(πs/L))/2 on 0 ≤ s ≤ L, h after;
// - kSpeedBump: a flat-topped hump: half-cosine ramps of L/4 up and down around a plateau of L/2.
// Each acts on the left track, the right track or both (heave/pitch vs roll).
#include <cstdint>

namespace sftc::plant {

enum class RoadEventKind : std::uint8_t { kBump, kPothole, kStep, kSpeedBump };
enum class RoadTracks : std::uint8_t { kBoth, kLeft, kRight };

struct RoadEvent {
  RoadEventKind kind = RoadEventKind::kBump;
  double start_m = 10.0;   ///< distance of the event's start from the road's origin
  double height_m = 0.05;  ///< h > 0 (a pothole goes down by h)
  double length_m = 0.5;   ///< L > 0
  RoadTracks tracks = RoadTracks::kBoth;
};

/// Height [m] of one event at road distance x_m (zero outside it, h after a step).
double road_event_height_m(const RoadEvent& event, double x_m);
/// std::invalid_argument if the event's height, length or start is not finite and in range.
void validate_road_event(const RoadEvent& event);

}  // namespace sftc::plant
