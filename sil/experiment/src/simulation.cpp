#include "experiment/simulation.hpp"

#include <cmath>
#include <stdexcept>

#include "control/controller.hpp"
#include "experiment/sensor_link.hpp"

namespace sftc::sil {
namespace {

std::int64_t ticks(double period_s, double step_s, const char* what) {
  const double n = std::round(period_s / step_s);
  if (n < 1.0 || std::abs(n * step_s - period_s) > 1e-6 * period_s) {
    throw std::invalid_argument(std::string(what) + " (" + std::to_string(period_s) +
                                " s) must be a whole multiple of the plant step (" +
                                std::to_string(step_s) + " s)");
  }
  return static_cast<std::int64_t>(n);
}

template <std::size_t N, typename V>
void copy_to(std::array<double, N>& dst, const V& src) {
  for (std::size_t i = 0; i < N; ++i)
    dst[i] = static_cast<double>(src[static_cast<Eigen::Index>(i)]);
}

}  // namespace

TraceRow trace_row(double t_s, const plant::Plant& plant, const Eigen::Vector4d& spool_cmd_m,
                   const Eigen::Vector4d& rho, const ControlSample& control) {
  TraceRow row;
  row.t_s = t_s;
  copy_to(row.x, plant.state());
  copy_to(row.spool_cmd_m, spool_cmd_m);
  copy_to(row.rho, rho);
  copy_to(row.pressure_ref_pa, control.pressure_ref_pa);
  copy_to(row.rho_hat, control.rho_hat);
  copy_to(row.road_m, plant.road().heights(t_s));
  copy_to(row.body_accel, plant.body_acceleration());
  return row;
}

VehicleParams true_vehicle(const Scenario& scenario, std::uint64_t seed, double nominal_tau_s) {
  VehicleParams nominal = kNominalVehicle;
  nominal.spool_tau_s = nominal_tau_s;
  return scenario.uncertain ? plant::draw_uncertain(nominal, seed, scenario.uncertainty) : nominal;
}

plant::RoadOptions run_road(const Scenario& scenario, std::uint64_t seed,
                            const VehicleParams& vehicle) {
  plant::RoadOptions road = scenario.road;
  // The road's speed is the one source of the time base and of the rear delay.
  road.set_kinematics(road.speed_mps, vehicle.wheelbase_m());
  if (scenario.road_seeded) road.iso8608.seed = seed;
  return road;
}

RunResult run_in_process(const RunConfig& config) {
  fw::Controller controller(config.controller);
  return run_loop(config,
                  [&controller](const plant::Outputs& y, std::uint64_t t_us, ControlSample& out) {
                    const fw::ControlOutput& o = controller.step(to_sensor_sample(y), t_us);
                    out.spool_cmd_m = o.spool_cmd_m.cast<double>();
                    out.pressure_ref_pa = o.pressure_ref_pa.cast<double>();
                    out.rho_hat = o.effectiveness.cast<double>();
                    out.bypass_open = o.bypass_open;
                  });
}

RunResult run_loop(const RunConfig& config, const ControlFn& control) {
  const Scenario& sc = config.scenario;
  RunResult result;
  result.true_vehicle = true_vehicle(sc, config.seed, config.controller.vehicle.spool_tau_s);
  plant::Plant plant(result.true_vehicle, run_road(sc, config.seed, result.true_vehicle), sc.plant);

  const double h = sc.plant.step_s;
  // The firmware period is a float; the plant counts whole RK4 steps per period.
  const std::int64_t per_control =
      ticks(static_cast<double>(config.controller.period_s), h, "control period");
  const std::int64_t per_record = ticks(config.record_period_s, h, "record period");
  const auto total = static_cast<std::int64_t>(std::llround(sc.duration_s / h));
  if (!config.on_row) result.trace.reserve(static_cast<std::size_t>(total / per_record + 1));
  std::optional<RideCriteria> ride;
  if (is_road_scenario(sc)) ride.emplace(sc.ride);

  ControlSample out;
  // The controller sees the sensors' reading; the trace keeps the true states.
  const bool sensed = sc.sensors.enabled();
  plant::SensorModel sensors(sc.sensors, config.seed,
                             static_cast<double>(config.controller.period_s));
  for (std::int64_t n = 0; n <= total; ++n) {
    const double t = static_cast<double>(n) * h;
    if (n % per_control == 0) {
      control(sensed ? sensors.measure(plant.outputs()) : plant.outputs(),
              static_cast<std::uint64_t>(std::llround(t * 1e6)), out);
      plant.set_bypass_open(out.bypass_open);
    }
    const Eigen::Vector4d& spool_cmd = out.spool_cmd_m;
    const Eigen::Vector4d rho = sc.faults.rho(t);
    if (n % per_record == 0) {
      if (config.on_row)
        config.on_row(trace_row(t, plant, spool_cmd, rho, out));
      else
        result.trace.push_back(trace_row(t, plant, spool_cmd, rho, out));
      // Each record-period sample stands for the interval after it: the criteria cover [0, T).
      if (ride && n < total) ride->add(ride_sample(plant), config.record_period_s);
    }
    if (n == total) break;
    plant.step(rho.cwiseProduct(spool_cmd));
    if (!plant.state().allFinite()) {
      result.finite = false;
      break;
    }
  }
  if (ride) result.ride = ride->results();
  return result;
}

}  // namespace sftc::sil
