// The SAFE state on every built-in road (issue 11), reported not asserted: the plant, the real ECU
// application (firmware/app) and the plant's lockstep link on the in-memory bus, every frame
// through the codec, with the SENSORS frames dropped from cycle DROP on (default 50), so the ECU
// holds 3 cycles, degrades and is SAFE from cycle DROP + 53 to the end. Its ride criteria against
// the conventional car (actuators removed) on the same road and seed: worst-corner DTL rms and
// lift-off, with the bypass (plant.bypass on: SAFE opens it) and without (the locked car).
// G_B and STEP (optional) replace the bypass conductance [m³/(s·Pa)] and the plant's RK4 step [s]
// (the bypass pole is integrated exactly, so any G_b is stable at the default 0.1 ms).
//   sftc_safe_roads [SEED] [DROP] [G_B STEP]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/ecu_app.hpp"
#include "app/lockstep_ecu.hpp"
#include "bus/plant_link.hpp"
#include "experiment/experiment.hpp"
#include "experiment/scenario.hpp"
#include "hal/inmemory/in_memory_bus.hpp"
#include "hal/inmemory/stepped_clock.hpp"
#include "protocol/suspension_dbc.hpp"

namespace {

using namespace sftc;

/// One lockstep run with SENSORS frames from index `drop_from` on never reaching the ECU.
sil::RunResult run_with_sensor_loss(const sil::RunConfig& config, std::uint32_t drop_from) {
  hal::SteppedClock clock;
  hal::InMemoryBus bus(clock);
  hal::CanPort& plant_port = *bus.attach(false);
  hal::CanPort& ecu_port = *bus.attach(false);
  app::EcuApp ecu(config.controller, app::SupervisorConfig{});
  app::LockstepEcu lockstep(ecu, app::period_us_of(config.controller));
  std::uint32_t sensor_frames = 0;
  std::uint32_t safe_cycles = 0;
  const auto run_ecu = [&]() -> bool {
    bool ran = false;
    hal::CanFrame f;
    while (ecu_port.receive(f) == hal::ErrorCode::kOk) {
      if (f.id == protocol::dbc::kSensors.can_id && sensor_frames++ >= drop_from) continue;
      ran = lockstep.on_frame(f, ecu_port) || ran;
    }
    if (ran && ecu.mode() == protocol::EcuMode::kSafe) ++safe_cycles;
    return ran;
  };
  sil::PlantLink link(plant_port, run_ecu, sil::PlantLink::kDefaultHoldCycles,
                      config.scenario.plant.bypass.open_on_timeout);
  sil::RunResult result = sil::run_loop(
      config, [&](const plant::Outputs& y, std::uint64_t t_us, sil::ControlSample& out) {
        clock.set(t_us);
        link(y, t_us, out);
      });
  std::fprintf(stderr, "  %s bypass %s: %u cycles SAFE\n", config.scenario.name.c_str(),
               config.scenario.plant.bypass.enabled ? "on" : "off", safe_cycles);
  return result;
}

double worst(const sil::PerCornerD& v) {
  double w = 0.0;
  for (double x : v) w = std::max(w, x);
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const auto drop = static_cast<std::uint32_t>(argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 50);
  const double conductance = argc > 3 ? std::strtod(argv[3], nullptr) : 0.0;
  const double step_s = argc > 4 ? std::strtod(argv[4], nullptr) : 0.0;
  std::printf(
      "SAFE from cycle %u + 53 on, seed %llu: worst-corner DTL rms / conventional's, "
      "lift-off fraction (conventional's)\n",
      drop, static_cast<unsigned long long>(seed));
  std::printf("%-14s %10s %10s %10s %12s %12s\n", "road", "bypass", "locked", "conv DTL",
              "lift bypass", "lift locked (conv)");
  std::vector<std::string> names{"nominal"};
  for (const char* const* name = sil::builtin_road_scenario_names(); *name != nullptr; ++name)
    names.emplace_back(*name);
  for (const std::string& name : names) {
    sil::Scenario sc = *sil::builtin_scenario(name);
    if (name == "nominal") {
      // The paper's road, with the road scenarios' tyre lift-off and bump stops, and a 1 nm bump
      // 1000 km away (never reached) so that the ride criteria are sampled.
      sc.plant.tyre_lift_off = true;
      sc.plant.bump_stop.enabled = true;
      plant::RoadEvent never;
      never.start_m = 1e6;
      never.height_m = 1e-9;
      sc.road.events.push_back(never);
    }
    const sil::Experiment base = sil::make_experiment(sc, "apid-smc", seed, 1.0 / 30.0, 1e-3, {});
    const sil::RunResult conventional = sil::run_in_process(sil::conventional_config(base));
    const sil::RunResult locked = run_with_sensor_loss(sil::run_config(base), drop);
    sc.plant.bypass.enabled = true;
    if (conductance > 0.0) sc.plant.bypass.conductance_m3_per_s_pa = conductance;
    if (step_s > 0.0) sc.plant.step_s = step_s;
    const sil::Experiment with = sil::make_experiment(sc, "apid-smc", seed, 1.0 / 30.0, 1e-3, {});
    const sil::RunResult bypass = run_with_sensor_loss(sil::run_config(with), drop);
    const double conv = worst(conventional.ride->dtl_rms);
    std::printf("%-14s %10.3f %10.3f %10.4f %12.4f %12.4f (%.4f)\n", name.c_str(),
                worst(bypass.ride->dtl_rms) / conv, worst(locked.ride->dtl_rms) / conv, conv,
                worst(bypass.ride->lift_off_fraction), worst(locked.ride->lift_off_fraction),
                worst(conventional.ride->lift_off_fraction));
  }
  return 0;
}
