// Issue 3 item 2: the signal resolutions of sil/protocol/suspension.dbc change the scenario
// metrics by < 2 % against the unquantized in-process run. Until sftc-sil's run loop has a bus
// path of its own (item 4, `--bus inproc`), this test replays sil::run_in_process's loop
// (sil/src/simulation.cpp) with the sensor and valve-command frames passed through the codec;
// with the codec removed it reproduces run_in_process bit for bit (checked first).
// Measured (Release, seed 1, tau 1/30 s): nominal worst 0.08 % (acc_heave peak); synchronous
// faults worst 1.1 % (pitch RMS) — that scenario moves ~1 % for any small perturbation (the 5 um
// spool steps alone give 1.1 %), the nominal run is the resolution-limited one. With the first
// layout (rates at 50 urad/s) the nominal roll peak moved 1.98 %, hence 19-bit rates.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "firmware/controller.hpp"
#include "plant/plant.hpp"
#include "protocol/messages.hpp"
#include "sil/controller_variant.hpp"
#include "sil/metrics.hpp"
#include "sil/scenario.hpp"
#include "sil/sensor_link.hpp"
#include "sil/simulation.hpp"

namespace {

using namespace sftc;
namespace proto = sftc::protocol;

constexpr double kMaxRelativeChange = 0.02;  // the bound
constexpr std::uint64_t kSeed = 1;
constexpr double kTauS = 1.0 / 30.0;

fw::SensorSample through_codec(const plant::Outputs& y, std::uint8_t alive) {
  proto::SensorFrame frame;
  for (std::size_t i = 0; i < proto::kCorners; ++i) {
    frame.pressure_pa[i] = static_cast<float>(y[static_cast<Eigen::Index>(i)]);
  }
  frame.heave_m = static_cast<float>(y[4]);
  frame.heave_rate_mps = static_cast<float>(y[5]);
  frame.pitch_rad = static_cast<float>(y[6]);
  frame.pitch_rate_radps = static_cast<float>(y[7]);
  frame.roll_rad = static_cast<float>(y[8]);
  frame.roll_rate_radps = static_cast<float>(y[9]);
  std::uint8_t payload[proto::dbc::kSensors.length_bytes] = {};
  proto::encode(frame, alive, payload);
  proto::SensorFrame rx;
  std::uint8_t rx_alive = 0;
  REQUIRE(proto::decode(payload, sizeof payload, rx, rx_alive) == proto::CodecStatus::kOk);
  fw::SensorSample s;
  s.pressure_pa =
      fw::Vec4(static_cast<fw::Real>(rx.pressure_pa[0]), static_cast<fw::Real>(rx.pressure_pa[1]),
               static_cast<fw::Real>(rx.pressure_pa[2]), static_cast<fw::Real>(rx.pressure_pa[3]));
  s.pose = fw::Vec3(static_cast<fw::Real>(rx.heave_m), static_cast<fw::Real>(rx.pitch_rad),
                    static_cast<fw::Real>(rx.roll_rad));
  s.rate =
      fw::Vec3(static_cast<fw::Real>(rx.heave_rate_mps), static_cast<fw::Real>(rx.pitch_rate_radps),
               static_cast<fw::Real>(rx.roll_rate_radps));
  return s;
}

Eigen::Vector4d through_codec(const fw::Vec4& spool_cmd_m, std::uint8_t alive) {
  proto::ValveCommandFrame frame;
  for (std::size_t i = 0; i < proto::kCorners; ++i) {
    frame.spool_cmd_m[i] = static_cast<float>(spool_cmd_m[static_cast<Eigen::Index>(i)]);
  }
  std::uint8_t payload[proto::dbc::kValveCommand.length_bytes] = {};
  proto::encode(frame, alive, payload);
  proto::ValveCommandFrame rx;
  std::uint8_t rx_alive = 0;
  REQUIRE(proto::decode(payload, sizeof payload, rx, rx_alive) == proto::CodecStatus::kOk);
  return {double{rx.spool_cmd_m[0]}, double{rx.spool_cmd_m[1]}, double{rx.spool_cmd_m[2]},
          double{rx.spool_cmd_m[3]}};
}

/// sil::run_in_process's loop (same order of plant and controller steps, same trace rows).
sil::Metrics run(const sil::RunConfig& config, bool quantize) {
  const sil::Scenario& sc = config.scenario;
  const VehicleParams vehicle =
      sil::true_vehicle(sc, config.seed, config.controller.vehicle.spool_tau_s);
  plant::RoadOptions road = sc.road;
  road.rear_delay_s = vehicle.rear_road_delay_s();
  plant::Plant plant(vehicle, road, sc.plant);
  fw::Controller controller(config.controller);
  const double h = sc.plant.step_s;
  const auto per_control =
      static_cast<std::int64_t>(std::round(static_cast<double>(config.controller.period_s) / h));
  const auto per_record = static_cast<std::int64_t>(std::round(config.record_period_s / h));
  const auto total = static_cast<std::int64_t>(std::llround(sc.duration_s / h));
  sil::Trace trace;
  Eigen::Vector4d spool_cmd = Eigen::Vector4d::Zero();
  std::uint8_t alive = 0;
  for (std::int64_t n = 0; n <= total; ++n) {
    const double t = static_cast<double>(n) * h;
    if (n % per_control == 0) {
      const fw::SensorSample y =
          quantize ? through_codec(plant.outputs(), alive) : sil::to_sensor_sample(plant.outputs());
      const fw::ControlOutput& out =
          controller.step(y, static_cast<std::uint64_t>(std::llround(t * 1e6)));
      spool_cmd = quantize ? through_codec(out.spool_cmd_m, alive) : out.spool_cmd_m.cast<double>();
      alive = static_cast<std::uint8_t>((alive + 1U) & 0x0FU);
    }
    const Eigen::Vector4d rho = sc.faults.rho(t);
    if (n % per_record == 0) {
      sil::TraceRow row;
      row.t_s = t;
      for (Eigen::Index i = 0; i < plant.state().size(); ++i)
        row.x[static_cast<std::size_t>(i)] = plant.state()[i];
      const Eigen::Vector3d acc = plant.body_acceleration();
      for (Eigen::Index i = 0; i < 3; ++i) row.body_accel[static_cast<std::size_t>(i)] = acc[i];
      trace.push_back(row);
    }
    if (n == total) break;
    plant.step(rho.cwiseProduct(spool_cmd));
    REQUIRE(plant.state().allFinite());
  }
  return sil::compute_metrics(trace);
}

double relative_change(double quantized, double reference) {
  return std::fabs(quantized - reference) / std::fabs(reference);
}

void require_small_change(const std::string& scenario, const std::string& controller) {
  sil::RunConfig config;
  config.scenario = *sil::builtin_scenario(scenario);
  config.controller = *sil::controller_variant(controller, kTauS);
  config.seed = kSeed;
  const sil::Metrics reference = sil::compute_metrics(sil::run_in_process(config).trace);
  const sil::Metrics replay = run(config, false);
  REQUIRE(replay.heave.rms == reference.heave.rms);  // the replayed loop is run_in_process's
  REQUIRE(replay.acc_roll.rms == reference.acc_roll.rms);
  const sil::Metrics quantized = run(config, true);
  for (const auto& axis : sil::metric_axes()) {
    for (const bool peak : {false, true}) {
      const double q = peak ? (quantized.*axis.member).peak : (quantized.*axis.member).rms;
      const double r = peak ? (reference.*axis.member).peak : (reference.*axis.member).rms;
      INFO(scenario << " " << controller << " " << axis.name << (peak ? " peak " : " rms ") << r
                    << " -> " << q << " (" << 100.0 * relative_change(q, r) << " %)");
      CHECK(relative_change(q, r) < kMaxRelativeChange);
      WARN(scenario << " " << axis.name << (peak ? " peak" : " rms") << " change "
                    << 100.0 * relative_change(q, r) << " %");
    }
  }
}

}  // namespace

TEST_CASE("codec quantization changes the nominal metrics by less than 2 %", "[closed-loop]") {
  // Property: issue 3 item 2's bound on the nominal road, APID-SMC, every metric axis, RMS and
  // peak.
  require_small_change("nominal", "apid-smc");
}

TEST_CASE("codec quantization changes the synchronous-fault metrics by less than 2 %",
          "[closed-loop]") {
  // Property: the same bound with all four corners failing (ρ̂ estimation runs on quantized y).
  require_small_change("synchronous-faults", "apid-smc");
}
