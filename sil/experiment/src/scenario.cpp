#include "experiment/scenario.hpp"

#include <cstdio>

namespace sftc::sil {
namespace {
constexpr const char* kNames[] = {"nominal",  "uncertain", "fault-fr",           "fault-fl",
                                  "fault-rr", "fault-rl",  "synchronous-faults", nullptr};
constexpr const char* kRoadNames[] = {"iso-a-10", "iso-a-20",   "iso-a-30",     "iso-b-10",
                                      "iso-b-20", "iso-b-30",   "iso-c-10",     "iso-c-20",
                                      "iso-c-30", "iso-d-10",   "iso-d-20",     "iso-d-30",
                                      "bump-10",  "pothole-10", "bump-left-10", nullptr};

/// The road scenarios' car: bump stops and tyre lift-off on, 10 s.
Scenario road_base(const std::string& name, double speed_mps) {
  Scenario s;
  s.name = name;
  s.duration_s = 10.0;
  s.road.speed_mps = speed_mps;
  s.plant.bump_stop.enabled = true;
  s.plant.tyre_lift_off = true;
  return s;
}

/// One event on a flat road at 20 m (2 s at 10 m/s: the car has 8 s to settle).
Scenario event_scenario(const std::string& name, plant::RoadEventKind kind, double height_m,
                        double length_m, plant::RoadTracks tracks) {
  Scenario s = road_base(name, 10.0);
  s.road.type = plant::RoadType::kFlat;
  plant::RoadEvent e;
  e.kind = kind;
  e.start_m = 20.0;
  e.height_m = height_m;
  e.length_m = length_m;
  e.tracks = tracks;
  s.road.events.push_back(e);
  return s;
}
}  // namespace

bool is_road_scenario(const Scenario& scenario) {
  return scenario.road.enabled &&
         (scenario.road.type != plant::RoadType::kPaper || !scenario.road.events.empty());
}

bool is_seeded(const Scenario& scenario) {
  return scenario.uncertain ||
         (scenario.road_seeded && scenario.road.type == plant::RoadType::kIso8608);
}

const char* const* builtin_scenario_names() {
  return kNames;
}

const char* const* builtin_road_scenario_names() {
  return kRoadNames;
}

std::optional<Scenario> builtin_scenario(const std::string& name) {
  Scenario s;
  s.name = name;
  if (name == "nominal") return s;
  if (name == "uncertain") {
    s.uncertain = true;
    return s;
  }
  for (std::size_t i = 0; i < kCorners; ++i) {
    if (name == std::string("fault-") + kCornerNames[i]) {
      // Figs 12-14: one actuator receives zero input for the whole run, on an uncertain model.
      s.faults = plant::FaultSchedule::dead_corner(i);
      s.uncertain = true;
      return s;
    }
  }
  if (name == "synchronous-faults") {
    s.faults = plant::FaultSchedule::synchronous();
    s.uncertain = true;
    return s;
  }
  // iso-<class>-<speed>: ISO 8608 class A-D, independent tracks, the run's seed draws the road.
  char cls = 0;
  int speed = 0;
  char tail = 0;
  if (std::sscanf(name.c_str(), "iso-%c-%d%c", &cls, &speed, &tail) == 2 && cls >= 'a' &&
      cls <= 'd' && (speed == 10 || speed == 20 || speed == 30) &&
      name == "iso-" + std::string(1, cls) + "-" + std::to_string(speed)) {
    Scenario r = road_base(name, speed);
    r.road.type = plant::RoadType::kIso8608;
    r.road.iso8608.gd_n0_m3 = *plant::iso8608_class_gd_n0(static_cast<char>(cls - 'a' + 'A'));
    r.road_seeded = true;
    return r;
  }
  using plant::RoadEventKind;
  using plant::RoadTracks;
  // A 50 mm cosine bump over 2 m on both tracks (heave and pitch), a 50 mm pothole over 1 m, the
  // bump on the left track alone (roll).
  if (name == "bump-10")
    return event_scenario(name, RoadEventKind::kBump, 0.05, 2.0, RoadTracks::kBoth);
  if (name == "pothole-10")
    return event_scenario(name, RoadEventKind::kPothole, 0.05, 1.0, RoadTracks::kBoth);
  if (name == "bump-left-10")
    return event_scenario(name, RoadEventKind::kBump, 0.05, 2.0, RoadTracks::kLeft);
  return std::nullopt;
}

}  // namespace sftc::sil
