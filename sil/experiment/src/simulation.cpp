#include "experiment/simulation.hpp"

#include <cmath>
#include <cstdint>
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
  // The road at the plant's own time serves the row and the body's acceleration both.
  if (t_s == plant.time_s()) {
    const Eigen::Vector4d road_m = plant.road_now_m();
    copy_to(row.road_m, road_m);
    copy_to(row.body_accel, plant.body_acceleration(road_m));
  } else {
    copy_to(row.road_m, plant.road().heights(t_s));
    copy_to(row.body_accel, plant.body_acceleration());
  }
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

namespace {

/// A run's rows into config.on_row, or kept for its RunResult::trace.
class RowSink {
 public:
  explicit RowSink(const RunConfig& config) : config_(config) {
    if (config.on_row) return;
    const auto rows = std::llround(config.scenario.duration_s / config.record_period_s);
    trace_.reserve(static_cast<std::size_t>(rows + 1));
  }
  void add(const TraceRow& row) {
    if (config_.on_row)
      config_.on_row(row);
    else
      trace_.push_back(row);
  }
  template <typename Loop>
  RunResult result(const Loop& loop) {
    RunResult result = loop.result();
    result.trace = std::move(trace_);
    return result;
  }

 private:
  const RunConfig& config_;
  Trace trace_;
};

/// A row at a time into config.on_row, or kept in RunResult::trace.
template <typename Loop>
RunResult drive(Loop& loop, const RunConfig& config) {
  RowSink sink(config);
  TraceRow row;
  while (loop.next(row)) sink.add(row);
  return sink.result(loop);
}

/// A result with the vehicle the plant simulates (the plant is built from it).
RunResult result_for(const RunConfig& config) {
  RunResult r;
  r.true_vehicle =
      true_vehicle(config.scenario, config.seed, config.controller.vehicle.spool_tau_s);
  return r;
}

plant::Plant make_plant(const RunConfig& config, const VehicleParams& vehicle) {
  const plant::RoadOptions road = run_road(config.scenario, config.seed, vehicle);
  // Samples of another road or step (a campaign point that sets the road): evaluated here.
  const auto& s = config.road_samples;
  if (!s || !plant::same_road(s->road().options(), road) ||
      s->step_s() != config.scenario.plant.step_s) {
    return plant::Plant(vehicle, road, config.scenario.plant);
  }
  return plant::Plant(vehicle, s, config.scenario.plant);
}

}  // namespace

namespace {
/// The road a run drives, its plant step and its steps: what both ways of sampling it need.
struct RunRoad {
  plant::RoadOptions road;
  double step_s = 0.0;
  std::int64_t steps = 0;
};
RunRoad run_road_of(const RunConfig& config) {
  const double h = config.scenario.plant.step_s;
  return {run_road(config.scenario, config.seed, result_for(config).true_vehicle), h,
          std::llround(config.scenario.duration_s / h)};
}
}  // namespace

void sample_road(const RunConfig& config, plant::RoadSamples& samples) {
  const RunRoad r = run_road_of(config);
  samples.assign(r.road, r.step_s, r.steps);
}

void start_road_samples(const RunConfig& config, plant::RoadSamples& samples) {
  const RunRoad r = run_road_of(config);
  samples.start(r.road, r.step_s, r.steps);
}

InProcessLoop::InProcessLoop(const RunConfig& config)
    : controller_(config.controller),
      control_([this](const plant::Outputs& y, std::uint64_t t_us, ControlSample& out) {
        const fw::ControlOutput& o = controller_.step(to_sensor_sample(y), t_us);
        out.spool_cmd_m = o.spool_cmd_m.cast<double>();
        out.pressure_ref_pa = o.pressure_ref_pa.cast<double>();
        out.rho_hat = o.effectiveness.cast<double>();
        out.bypass_open = o.bypass_open;
      }),
      loop_(config, control_) {}

RunResult run_in_process(const RunConfig& config) {
  InProcessLoop loop(config);
  return drive(loop, config);
}

namespace {
void step_side_by_side(PlantLoop& a, PlantLoop& b) {
  plant::step_side_by_side(a.plant(), a.applied_input(), b.plant(), b.applied_input());
  a.end_step();
  b.end_step();
}
}  // namespace

std::pair<RunResult, RunResult> run_in_process_side_by_side(const RunConfig& a,
                                                            const RunConfig& b) {
  InProcessLoop loop_a(a), loop_b(b);
  RowSink sink_a(a), sink_b(b);
  PlantLoop& pa = loop_a.plant_loop();
  PlantLoop& pb = loop_b.plant_loop();
  TraceRow row;
  // Each loop goes through next()'s pieces in next()'s order; only the plants' steps pair up.
  while (!pa.done() && !pb.done()) {
    if (pa.begin_step(row)) sink_a.add(row);
    if (pb.begin_step(row)) sink_b.add(row);
    const bool ready_a = pa.ready_to_step(), ready_b = pb.ready_to_step();
    if (ready_a && ready_b)
      step_side_by_side(pa, pb);
    else if (ready_a)
      pa.finish_step();
    else if (ready_b)
      pb.finish_step();
  }
  // The longer run goes on alone (next() begins with the step begin_step has not yet seen).
  while (pa.next(row)) sink_a.add(row);
  while (pb.next(row)) sink_b.add(row);
  return {sink_a.result(loop_a), sink_b.result(loop_b)};
}

PlantLoop::PlantLoop(const RunConfig& config, const ControlFn& control)
    : config_(config),
      control_(control),
      result_(result_for(config)),
      plant_(make_plant(config, result_.true_vehicle)),
      h_s_(config.scenario.plant.step_s),
      // The firmware period is a float; the plant counts whole RK4 steps per period.
      per_control_(ticks(static_cast<double>(config.controller.period_s), h_s_, "control period")),
      per_record_(ticks(config.record_period_s, h_s_, "record period")),
      total_(static_cast<std::int64_t>(std::llround(config.scenario.duration_s / h_s_))),
      // The controller sees the sensors' reading; the trace keeps the true states.
      sensed_(config.scenario.sensors.enabled()),
      sensors_(config.scenario.sensors, config.seed,
               static_cast<double>(config.controller.period_s)) {
  if (is_road_scenario(config.scenario)) ride_.emplace(config.scenario.ride);
}

bool PlantLoop::next(TraceRow& row) {
  if (row_pending_step_) {
    row_pending_step_ = false;
    if (!finish_step()) return false;
  }
  while (!done_) {
    if (begin_step(row)) {
      row_pending_step_ = true;
      return true;
    }
    if (!finish_step()) return false;
  }
  return false;
}

bool PlantLoop::begin_step(TraceRow& row) {
  const double t = static_cast<double>(n_) * h_s_;
  // begin_step sees every n_ once, in order: the periods are counted, not divided out.
  if (n_ == next_control_n_) {
    next_control_n_ += per_control_;
    if (config_.cancel != nullptr && config_.cancel->load(std::memory_order_relaxed)) {
      done_ = true;
      return false;
    }
    control_(sensed_ ? sensors_.measure(plant_.outputs()) : plant_.outputs(),
             static_cast<std::uint64_t>(std::llround(t * 1e6)), out_);
    plant_.set_bypass_open(out_.bypass_open);
  }
  rho_ = config_.scenario.faults.rho(t);
  if (n_ != next_record_n_) return false;
  next_record_n_ += per_record_;
  row = trace_row(t, plant_, out_.spool_cmd_m, rho_, out_);
  metrics_.add(row);
  // Each record-period sample stands for the interval after it: the criteria cover [0, T).
  if (ride_ && n_ < total_) ride_->add(ride_sample(plant_, row), config_.record_period_s);
  return true;
}

bool PlantLoop::ready_to_step() {
  if (n_ == total_) done_ = true;
  return !done_;
}

bool PlantLoop::end_step() {
  if (!plant_.state().allFinite()) {
    result_.finite = false;
    done_ = true;
    return false;
  }
  ++n_;
  return true;
}

bool PlantLoop::finish_step() {
  if (!ready_to_step()) return false;
  plant_.step(applied_input());
  return end_step();
}

RunResult PlantLoop::result() const {
  RunResult r = result_;
  r.metrics = metrics_.result();
  r.rows = metrics_.rows();
  if (ride_) r.ride = ride_->results();
  return r;
}

RunResult run_loop(const RunConfig& config, const ControlFn& control) {
  PlantLoop loop(config, control);
  return drive(loop, config);
}

}  // namespace sftc::sil
