#pragma once
// The in-process run: plant and firmware core in one loop, no bus. The plant integrates at its
// RK4 step; the controller runs once per control period on y, its command held in between.
#include <cstdint>
#include <vector>

#include "firmware/controller_params.hpp"
#include "sil/scenario.hpp"
#include "sil/trace.hpp"

namespace sftc::sil {

struct RunConfig {
  Scenario scenario{};
  fw::ControllerParams controller{};
  std::uint64_t seed = 1;
  double record_period_s = 1e-3;  ///< trace row spacing
};

struct RunResult {
  Trace trace;
  VehicleParams true_vehicle{};
  bool finite = true;  ///< false if the plant state left the finite numbers (run stopped there)
};

/// The vehicle the plant simulates: nominal, or drawn from the seed when the scenario is uncertain.
VehicleParams true_vehicle(const Scenario& scenario, std::uint64_t seed, double nominal_tau_s);

RunResult run_in_process(const RunConfig& config);

}  // namespace sftc::sil
