#include "bus/realtime_loops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "app/frame_builder.hpp"
#include "bus/plant_link.hpp"
#include "plant/sensors.hpp"
#include "protocol/messages.hpp"
#include "protocol/suspension_dbc.hpp"

namespace sftc::sil {

namespace {

using hal::rt::monotonic_ns;
using hal::rt::sleep_until_ns;
using hal::rt::wait_readable_until_ns;

constexpr std::uint64_t kMinSleep_ns = 100000;  // of each period, at least, off the CPU
constexpr std::uint64_t kFirstFrameTimeout_ns = 10ULL * 1000000000ULL;  // the plant never started
constexpr std::uint64_t kSafeAfterCycles = 3 + 50 + 10;  // hold + DEGRADED cycles, and a margin
constexpr std::uint64_t kStatusCycle_ns = 10000000ULL;   // ECU_STATUS every 10 ms

double us_between(std::uint64_t later_ns, std::uint64_t earlier_ns) {
  return (static_cast<double>(later_ns) - static_cast<double>(earlier_ns)) / 1000.0;
}

}  // namespace

void run_ecu_realtime(app::EcuApp& ecu, hal::PollableCanPort& port, const EcuRealtimeOptions& o,
                      const volatile std::sig_atomic_t& stop, EcuRealtimeReport& report) {
  const std::uint64_t period_ns = o.period_us * 1000ULL;
  // The wait for a late frame must end in time to sleep before the next deadline's spin, or a
  // run of stale cycles would keep the core busy for good.
  const std::uint64_t spin_ns = o.spin_us * 1000ULL;
  const std::uint64_t window_ns = std::min<std::uint64_t>(
      o.sensor_window_us * 1000ULL,
      period_ns > spin_ns + kMinSleep_ns ? period_ns - spin_ns - kMinSleep_ns : 0);
  // The plant publishes SENSORS then SYNC(k) on its absolute grid origin + k·T. A frame can come
  // late, never early, so the earliest (arrival − k·T) seen is the grid plus the least transport
  // delay: the ECU's deadlines sit `lead` before it. The first frames of a cold process are late;
  // later ones pull the origin in. Same clock, so no drift to follow.
  std::uint64_t origin_ns = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t last_frame_ns = 0;
  std::int64_t latest_step = -1;  ///< the newest SYNC step seen
  const auto feed = [&] {
    hal::CanFrame frame;
    bool any = false;
    while (port.receive(frame) == hal::ErrorCode::kOk) {
      std::uint32_t step = 0;
      if (ecu.on_frame(frame, step)) {
        const std::uint64_t slot_ns = static_cast<std::uint64_t>(step) * period_ns;
        const std::uint64_t arrival_ns = frame.timestamp_us * 1000ULL;
        if (arrival_ns > slot_ns) origin_ns = std::min(origin_ns, arrival_ns - slot_ns);
        latest_step = std::max(latest_step, static_cast<std::int64_t>(step));
      }
      any = true;
    }
    if (any) last_frame_ns = monotonic_ns();
  };
  while (stop == 0 && origin_ns == std::numeric_limits<std::uint64_t>::max()) {
    if (!wait_readable_until_ns(port.read_fd(), monotonic_ns() + kFirstFrameTimeout_ns)) return;
    feed();
  }
  const auto deadline_of = [&](std::uint64_t k) {
    return origin_ns + k * period_ns - o.lead_us * 1000ULL;
  };
  // The plant counts as gone only after the supervisor has had its 3 + 50 cycles to reach SAFE
  // and an ECU_STATUS (every 10 ms) has said so: the bus sees SAFE before the ECU gives up.
  const std::uint64_t idle_ns = std::max<std::uint64_t>(
      o.idle_timeout_us * 1000ULL, kSafeAfterCycles * period_ns + 2 * kStatusCycle_ns);
  std::uint64_t k = (monotonic_ns() - origin_ns) / period_ns, previous_wake_ns = 0;
  while (stop == 0) {
    ++k;
    sleep_until_ns(deadline_of(k), o.spin_us * 1000ULL);
    const std::uint64_t wake_ns = monotonic_ns();
    if (wake_ns >= deadline_of(k) + period_ns) {  // overran whole periods: skip them, say so
      const std::uint64_t skipped = (wake_ns - deadline_of(k)) / period_ns;
      report.missed_deadlines += skipped;
      k += skipped;
    }
    const std::uint64_t deadline_ns = deadline_of(k);
    report.wake_lateness_us.add(us_between(wake_ns, deadline_ns));
    if (previous_wake_ns != 0) report.period_us.add(us_between(wake_ns, previous_wake_ns));
    previous_wake_ns = wake_ns;
    // Spin for this cycle's frames (SENSORS then SYNC(k)) rather than block: waking a halted
    // (virtual) CPU from poll() costs 200-350 us on these machines. A frame of an earlier slot
    // that came late is taken on the way, but does not end the wait.
    const std::uint64_t window_end_ns = deadline_ns + window_ns;
    do {
      feed();
    } while (latest_step < static_cast<std::int64_t>(k) && monotonic_ns() < window_end_ns);
    if (latest_step < static_cast<std::int64_t>(k)) ++report.stale_cycles;
    const std::uint64_t ready_ns = monotonic_ns();
    ecu.run_cycle(static_cast<std::uint32_t>(k), (ready_ns - origin_ns) / 1000ULL, port);
    report.compute_us.add(us_between(monotonic_ns(), ready_ns));
    ++report.cycles;
    if (monotonic_ns() - last_frame_ns > idle_ns) break;  // the plant is done (or gone)
  }
}

RunResult run_plant_realtime(const RunConfig& config, hal::CanPort& port,
                             const PlantRealtimeOptions& o, const volatile std::sig_atomic_t& stop,
                             PlantRealtimeReport& report) {
  const Scenario& sc = config.scenario;
  RunResult result;
  result.true_vehicle = true_vehicle(sc, config.seed, config.controller.vehicle.spool_tau_s);
  plant::Plant plant(result.true_vehicle, run_road(sc, config.seed, result.true_vehicle), sc.plant);
  plant::SensorModel sensors(sc.sensors, config.seed,
                             static_cast<double>(config.controller.period_s));
  const bool sensed = sc.sensors.enabled();

  const double h = sc.plant.step_s;
  const double period_s = static_cast<double>(config.controller.period_s);
  const auto per_control = static_cast<std::int64_t>(std::llround(period_s / h));
  const auto per_record = static_cast<std::int64_t>(std::llround(config.record_period_s / h));
  if (per_control < 1 || per_record < 1 || per_control % per_record != 0) {
    throw std::invalid_argument("real time needs the record period to divide the control period");
  }
  const auto periods = static_cast<std::int64_t>(std::llround(sc.duration_s / period_s));
  const auto step_ns = static_cast<std::uint64_t>(std::llround(h * 1e9));
  const std::uint64_t period_ns = static_cast<std::uint64_t>(per_control) * step_ns;

  ControlSample control;
  control.pressure_ref_pa.setConstant(std::numeric_limits<double>::quiet_NaN());  // not on the bus
  Eigen::Vector4d pending = Eigen::Vector4d::Zero();
  plant::BypassState pending_bypass{};
  std::uint64_t pending_arrival_ns = 0;
  bool has_pending = false;
  std::uint32_t missed = 0;
  std::uint8_t alive = 0;
  const auto publish = [&](std::int64_t k) {
    const plant::Outputs y = sensed ? sensors.measure(plant.outputs()) : plant.outputs();
    hal::CanFrame f = app::frame_for(protocol::dbc::kSensors);
    const auto counter = static_cast<std::uint8_t>(k & 0x0F);
    protocol::encode(sensor_frame(y), counter, f.data.data(), f.data.size());
    port.send(f);
    // SYNC(k) tells the ECU which grid slot this is (it does not pace it, as in lockstep).
    hal::CanFrame sync = app::frame_for(protocol::dbc::kSync);
    protocol::encode(protocol::SyncFrame{static_cast<std::uint32_t>(k)}, counter, sync.data.data(),
                     sync.data.size());
    port.send(sync);
  };
  const auto take_frames = [&] {
    hal::CanFrame f;
    while (port.receive(f) == hal::ErrorCode::kOk) {
      if (f.id == protocol::dbc::kValveCommand.can_id) {
        protocol::ValveCommandFrame cmd;
        if (protocol::decode(f.data.data(), f.len, cmd, alive) != protocol::CodecStatus::kOk) {
          ++report.rejected;
          continue;
        }
        for (int i = 0; i < 4; ++i)
          pending[i] = static_cast<double>(cmd.spool_cmd_m[static_cast<std::size_t>(i)]);
        pending_bypass = cmd.bypass_open;
        // Kernel receive time on CLOCK_MONOTONIC [us]: when the command reached the actuator.
        // Of two commands in one period the later-received one wins (a ZOH valve driver).
        pending_arrival_ns = f.timestamp_us * 1000ULL;
        has_pending = true;
      } else if (f.id == protocol::dbc::kEcuStatus.can_id) {
        protocol::EcuStatusFrame status;
        if (protocol::decode(f.data.data(), f.len, status, alive) == protocol::CodecStatus::kOk) {
          for (int i = 0; i < 4; ++i)
            control.rho_hat[i] =
                static_cast<double>(status.effectiveness[static_cast<std::size_t>(i)]);
        }
      }
    }
  };

  const std::uint64_t t0_ns = monotonic_ns() + o.start_delay_us * 1000ULL;
  sleep_until_ns(t0_ns, o.spin_us * 1000ULL);
  result.trace.push_back(trace_row(0.0, plant, control.spool_cmd_m, sc.faults.rho(0.0), control));
  publish(0);
  for (std::int64_t k = 1; k <= periods && stop == 0; ++k) {
    const std::uint64_t deadline_ns = t0_ns + static_cast<std::uint64_t>(k) * period_ns;
    sleep_until_ns(deadline_ns, o.spin_us * 1000ULL);
    const std::uint64_t wake_ns = monotonic_ns();
    report.wake_lateness_us.add(us_between(wake_ns, deadline_ns));
    if (wake_ns >= deadline_ns + period_ns) ++report.missed_deadlines;
    take_frames();
    const bool got = has_pending;
    if (got) {
      ++report.commands;
      missed = 0;
    } else {
      ++report.missing_commands;
      if (++missed > o.hold_cycles) {  // held too long: the plant's own fallback
        control.spool_cmd_m.setZero();
        control.bypass_open.fill(sc.plant.bypass.open_on_timeout);
        plant.set_bypass_open(control.bypass_open);
      }
    }
    // [t_{k-1}, t_k]: the old command until the new one arrived, the new one after.
    const std::uint64_t interval_start_ns = deadline_ns - period_ns;
    for (std::int64_t j = 0; j < per_control; ++j) {
      const std::int64_t n = (k - 1) * per_control + j;
      const double t = static_cast<double>(n) * h;
      if (has_pending &&
          pending_arrival_ns <= interval_start_ns + static_cast<std::uint64_t>(j) * step_ns) {
        control.spool_cmd_m = pending;
        control.bypass_open = pending_bypass;
        plant.set_bypass_open(control.bypass_open);
        has_pending = false;
      }
      const Eigen::Vector4d rho = sc.faults.rho(t);
      if (j != 0 && n % per_record == 0)
        result.trace.push_back(trace_row(t, plant, control.spool_cmd_m, rho, control));
      plant.step(rho.cwiseProduct(control.spool_cmd_m));
    }
    if (has_pending) {  // arrived within the last RK4 step: it acts from t_k
      control.spool_cmd_m = pending;
      control.bypass_open = pending_bypass;
      plant.set_bypass_open(control.bypass_open);
      has_pending = false;
    }
    if (!plant.state().allFinite()) {
      result.finite = false;
      break;
    }
    const double t_k = static_cast<double>(k * per_control) * h;
    result.trace.push_back(trace_row(t_k, plant, control.spool_cmd_m, sc.faults.rho(t_k), control));
    publish(k);
  }
  return result;
}

}  // namespace sftc::sil
