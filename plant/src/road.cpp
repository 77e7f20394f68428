#include "plant/road.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sftc::plant {
namespace {
constexpr double kPi = 3.14159265358979323846;

bool applies(RoadTracks tracks, bool left) {
  return tracks == RoadTracks::kBoth || (tracks == RoadTracks::kLeft) == left;
}
bool same_event(const RoadEvent& a, const RoadEvent& b) {
  return a.kind == b.kind && a.start_m == b.start_m && a.height_m == b.height_m &&
         a.length_m == b.length_m && a.tracks == b.tracks;
}

bool same_iso(const Iso8608Options& a, const Iso8608Options& b) {
  return a.gd_n0_m3 == b.gd_n0_m3 && a.waviness == b.waviness && a.band_low_cpm == b.band_low_cpm &&
         a.band_high_cpm == b.band_high_cpm && a.seed == b.seed && a.tracks == b.tracks &&
         a.coherence_cutoff_cpm == b.coherence_cutoff_cpm && a.spacing_m == b.spacing_m &&
         a.period_m == b.period_m;
}
}  // namespace

bool same_road(const RoadOptions& a, const RoadOptions& b) {
  return a.enabled == b.enabled && a.type == b.type && a.omega_scale == b.omega_scale &&
         a.rear_delay_s == b.rear_delay_s && a.speed_mps == b.speed_mps &&
         same_iso(a.iso8608, b.iso8608) && a.profile == b.profile && a.fade_in_m == b.fade_in_m &&
         std::equal(a.events.begin(), a.events.end(), b.events.begin(), b.events.end(), same_event);
}

bool same_front_axle(const RoadOptions& a, const RoadOptions& b) {
  RoadOptions b_with_a_delay = b;
  b_with_a_delay.rear_delay_s = a.rear_delay_s;
  return same_road(a, b_with_a_delay);
}

Road::Road(const RoadOptions& options) : options_(options) {
  const bool by_distance = options_.type != RoadType::kPaper || !options_.events.empty();
  if (by_distance && !(options_.speed_mps > 0.0 && std::isfinite(options_.speed_mps))) {
    throw std::invalid_argument("road: speed must be > 0 m/s");
  }
  if (!(options_.rear_delay_s >= 0.0) || !(options_.fade_in_m >= 0.0)) {
    throw std::invalid_argument("road: rear delay and fade-in must be >= 0");
  }
  for (const RoadEvent& e : options_.events) validate_road_event(e);
  if (options_.type == RoadType::kIso8608) {
    table_ = std::make_shared<const TrackTable>(generate_iso8608(options_.iso8608));
  } else if (options_.type == RoadType::kProfile) {
    if (!options_.profile || options_.profile->size() < 2) {
      throw std::invalid_argument("road: a profile road needs a loaded profile");
    }
    table_ = options_.profile;
  }
}

void Road::paper_front(double t_s, double& right_m, double& left_m) const {
  if (t_s < 0.0) {
    right_m = left_m = 0.0;
    return;
  }
  // The two tracks share the 2ω and 0.2ω sines: the same calls on the same arguments, summed in
  // the same order as one track at a time (bit-identical).
  const double w = options_.omega_scale;
  const double s2 = std::sin(2.0 * w * t_s);
  const double s02 = std::sin(0.2 * w * t_s);
  right_m = 0.01 * s2 + 0.005 * std::sin(10.0 * w * t_s) + 0.02 * s02;
  left_m = 0.015 * s2 + 0.009 * std::sin(11.0 * w * t_s) + 0.02 * s02;
}

double Road::track_m(bool left, double x_m) const {
  if (x_m < 0.0) return 0.0;
  double h = 0.0;
  if (table_) {
    h = table_->height(left ? table_->left_m : table_->right_m, x_m);
    if (x_m < options_.fade_in_m) h *= 0.5 * (1.0 - std::cos(kPi * x_m / options_.fade_in_m));
  }
  for (const RoadEvent& e : options_.events) {
    if (applies(e.tracks, left)) h += road_event_height_m(e, x_m);
  }
  return h;
}

Eigen::Vector2d Road::axle_m(double axle_t_s) const {
  if (!options_.enabled) return Eigen::Vector2d::Zero();
  Eigen::Vector2d h;
  const double x_m = options_.speed_mps * axle_t_s;
  if (options_.type != RoadType::kPaper) return {track_m(false, x_m), track_m(true, x_m)};
  paper_front(axle_t_s, h[0], h[1]);
  if (options_.events.empty()) return h;
  return h + Eigen::Vector2d{track_m(false, x_m), track_m(true, x_m)};
}

Eigen::Vector4d Road::heights(double t_s) const {
  Eigen::Vector4d h;
  h << axle_m(t_s), axle_m(t_s - options_.rear_delay_s);
  return h;
}

}  // namespace sftc::plant
