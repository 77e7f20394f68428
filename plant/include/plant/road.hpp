#pragma once
// Road heights under the four tyres, one road model for every road type:
// - kPaper: the paper's three sines in time (model.md §8.1), the default;
// - kFlat: zero (a base for events);
// - kIso8608: a random road from the ISO 8608 PSD (road_iso8608.hpp);
// - kProfile: a measured road from a CSV (road_profile_csv.hpp).
// Events (road_events.hpp) are added on top of any type. Distance-based parts put the front axle at
// x = v·t and the rear axle at v·(t − τ_c) = v·t − wheelbase; the right track feeds fr and rr, the
// left track fl and rl; every height is zero before x = 0.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "plant/road_events.hpp"
#include "plant/road_iso8608.hpp"
#include "plant/road_track.hpp"

namespace sftc::plant {

enum class RoadType : std::uint8_t { kPaper, kFlat, kIso8608, kProfile };

struct RoadOptions {
  bool enabled = true;
  RoadType type = RoadType::kPaper;
  /// Angular-frequency scale of the paper's sines: π (default; the PDF lost it) or 1 (literal
  /// text).
  double omega_scale = 3.14159265358979323846;
  double rear_delay_s = 0.0;  ///< τ_c = wheelbase / speed_mps; set both with set_kinematics()
  double speed_mps = 22.0;    ///< forward speed v (the paper's v_c)
  Iso8608Options iso8608{};   ///< kIso8608
  std::shared_ptr<const TrackTable> profile;  ///< kProfile: from load_road_profile_csv()
  /// kIso8608 and kProfile: the heights rise in over this distance by a half cosine (no jump at
  /// t = 0 that would kick the car).
  double fade_in_m = 10.0;
  std::vector<RoadEvent> events;  ///< added to the road at their distances

  /// The one way to set the time base and the rear delay together: v and τ_c = wheelbase/v.
  void set_kinematics(double forward_speed_mps, double wheelbase_m) {
    speed_mps = forward_speed_mps;
    rear_delay_s = wheelbase_m / forward_speed_mps;
  }
};

/// Whether two roads give the same heights at every time: every option equal, a profile the same
/// loaded table (by identity). Keep it in step with RoadOptions and its members.
bool same_road(const RoadOptions& a, const RoadOptions& b);
/// Whether the front axle's tracks are the same at every time: same_road but for the rear delay
/// (vehicles that differ in wheelbase share their front track).
bool same_front_axle(const RoadOptions& a, const RoadOptions& b);

class Road {
 public:
  /// Generates an ISO road here (a few ms). std::invalid_argument for inconsistent options.
  explicit Road(const RoadOptions& options);
  /// Heights [m] at (fr, fl, rr, rl); zero before t = 0 (and before τ_c at the rear).
  Eigen::Vector4d heights(double t_s) const;
  /// One axle's (right, left) heights at its own time: heights(t) is axle_m(t) at the front and
  /// axle_m(t − τ_c) at the rear, bit for bit.
  Eigen::Vector2d axle_m(double axle_t_s) const;
  /// Heights of the distance-based part (table, fade-in, events) of one track at distance x_m.
  double left_m(double x_m) const { return track_m(true, x_m); }
  double right_m(double x_m) const { return track_m(false, x_m); }
  const RoadOptions& options() const { return options_; }

 private:
  /// The paper's sines of the right and the left track at t_s (zero before 0).
  void paper_front(double t_s, double& right_m, double& left_m) const;
  double track_m(bool left, double x_m) const;
  RoadOptions options_;
  std::shared_ptr<const TrackTable> table_;  ///< null for kPaper and kFlat
};

}  // namespace sftc::plant
