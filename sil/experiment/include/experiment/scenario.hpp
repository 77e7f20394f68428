#pragma once
// A scenario: what the road, the faults and the vehicle's true parameters are, for how long.
#include <cstdint>
#include <optional>
#include <string>

#include "control/controller_params.hpp"
#include "plant/fault_schedule.hpp"
#include "plant/plant.hpp"
#include "plant/road.hpp"
#include "plant/sensors.hpp"
#include "plant/uncertainty.hpp"

namespace sftc::sil {

struct Scenario {
  std::string name = "nominal";
  double duration_s = 10.0;
  plant::RoadOptions road{};  ///< rear delay is filled in from the true vehicle
  plant::FaultSchedule faults{};
  bool uncertain = false;  ///< draw the true vehicle from the seed (model.md §8.3)
  plant::UncertaintySpec uncertainty{};
  plant::PlantOptions plant{};
  plant::SensorSpec sensors{};  ///< noise, bias, delay per measured output; off by default
};

/// Built-in scenarios: nominal, uncertain, fault-fr, fault-fl, fault-rr, fault-rl,
/// synchronous-faults.
std::optional<Scenario> builtin_scenario(const std::string& name);
const char* const* builtin_scenario_names();  ///< null-terminated list

}  // namespace sftc::sil
