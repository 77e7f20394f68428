#pragma once
// A scenario: what the road, the faults and the vehicle's true parameters are, for how long.
#include <cstdint>
#include <optional>
#include <string>

#include "control/controller_params.hpp"
#include "experiment/ride_criteria.hpp"
#include "plant/fault_schedule.hpp"
#include "plant/plant.hpp"
#include "plant/road.hpp"
#include "plant/sensors.hpp"
#include "plant/uncertainty.hpp"

namespace sftc::sil {

/// [CHOSEN] The driver's seat: 0.2 m forward of the CG and 0.35 m to its left, so pitch and roll
/// reach the seat (ride-evaluation.md "Comfort").
inline constexpr RideCriteriaOptions kDefaultSeatPoint{0.2, 0.35};

struct Scenario {
  std::string name = "nominal";
  double duration_s = 10.0;
  plant::RoadOptions road{};  ///< rear delay is filled in from the true vehicle
  plant::FaultSchedule faults{};
  bool uncertain = false;  ///< draw the true vehicle from the seed (model.md §8.3)
  plant::UncertaintySpec uncertainty{};
  plant::PlantOptions plant{};
  plant::SensorSpec sensors{};  ///< noise, bias, delay per measured output; off by default
  /// The run's seed picks the ISO 8608 road's seed (road.iso8608.seed is then ignored).
  bool road_seeded = false;
  RideCriteriaOptions ride{kDefaultSeatPoint};  ///< where the seat point is
};

/// A road scenario (any road but the paper's sines, or events on it): its runs report the ride
/// criteria with the conventional and the locked car as references (README "Metrics").
bool is_road_scenario(const Scenario& scenario);
/// The seed matters: uncertain parameters or a seeded road.
bool is_seeded(const Scenario& scenario);

/// Built-in scenarios: nominal, uncertain, fault-fr, fault-fl, fault-rr, fault-rl,
/// synchronous-faults (the paper's), and the road scenarios (builtin_road_scenario_names()).
std::optional<Scenario> builtin_scenario(const std::string& name);
const char* const* builtin_scenario_names();       ///< the paper's, null-terminated
const char* const* builtin_road_scenario_names();  ///< iso-a-10 … iso-d-30, bump-10, …

}  // namespace sftc::sil
