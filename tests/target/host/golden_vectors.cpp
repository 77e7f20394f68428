// sftc-golden-vectors: records the golden vectors the target tests replay. Runs a built-in
// scenario in process on the host (plant + firmware core, sil::run_loop), and for every control
// period writes the controller's float inputs y and outputs (spool commands, pressure references,
// ρ̂, flags), plus the VALVE_CMD payload that the ECU app (firmware/app EcuApp, fed the same
// SENSORS and SYNC frames the target test will send) answers with.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/ecu_app.hpp"
#include "control/gain_sets.hpp"
#include "experiment/scenario.hpp"
#include "experiment/sensor_link.hpp"
#include "experiment/simulation.hpp"
#include "golden_format.hpp"
#include "golden_frames.hpp"

using namespace sftc;

namespace {

/// A CanPort that keeps the last VALVE_CMD the ECU sent (the generator needs no bus).
class CapturePort final : public hal::CanPort {
 public:
  hal::ErrorCode send(const hal::CanFrame& frame) override {
    if (frame.id == protocol::dbc::kValveCommand.can_id) {
      valve = frame;
      ++valve_frames;
    }
    return hal::ErrorCode::kOk;
  }
  hal::ErrorCode receive(hal::CanFrame& /*frame*/) override { return hal::ErrorCode::kEmpty; }
  hal::BusState state() const override { return hal::BusState::kErrorActive; }
  const hal::CanCounters& counters() const override { return counters_; }

  hal::CanFrame valve{};
  std::uint32_t valve_frames = 0;

 private:
  hal::CanCounters counters_{};
};

int run(int argc, char** argv) {
  CLI::App cli{"sftc-golden-vectors: record a host run for the target golden-vector tests"};
  std::string out_path;
  std::string scenario_name = "synchronous-faults";
  double seconds = 5.0;
  std::uint64_t seed = 1;
  std::string law_name = "paper";
  cli.add_option("--out", out_path, "output file (binary, tests/target/golden_format.hpp)")
      ->required();
  cli.add_option("--scenario", scenario_name, "built-in scenario")->capture_default_str();
  cli.add_option("--seconds", seconds, "recorded duration [s], at least 2")
      ->check(CLI::Range(2.0, 60.0))
      ->capture_default_str();
  cli.add_option("--seed", seed, "uncertain-vehicle seed")->capture_default_str();
  cli.add_option("--law", law_name,
                 "chassis law: paper (the paper's SMC) or ride (a road scenario)")
      ->check(CLI::IsMember({"paper", "ride"}))
      ->capture_default_str();
  cli.footer(
      "Exit status: 0 written, 1 the run diverged or the file could not be written, 2 usage.");
  CLI11_PARSE(cli, argc, argv);

  auto scenario = sil::builtin_scenario(scenario_name);
  if (!scenario) {
    std::cerr << "sftc-golden-vectors: --scenario " << scenario_name
              << ": not a built-in scenario\n";
    return 2;
  }
  scenario->duration_s = seconds;
  sil::RunConfig cfg;
  cfg.scenario = *scenario;
  // The same parameters the target images build (control/gain_sets.hpp, τ = 1/30 s APID-SMC).
  const std::uint32_t law = law_name == "ride" ? golden::kRideLaw : golden::kPaperLaw;
  cfg.controller = golden::params_for_law(law);
  cfg.seed = seed;

  fw::Controller controller(cfg.controller);
  app::EcuApp ecu(cfg.controller, app::SupervisorConfig{});
  app::LockstepEcu lockstep(ecu, app::period_us_of(cfg.controller));
  CapturePort port;
  std::vector<golden::Record> records;
  std::uint32_t step = 0;
  const sil::RunResult run =
      sil::run_loop(cfg, [&](const plant::Outputs& y, std::uint64_t t_us, sil::ControlSample& out) {
        const fw::SensorSample s = sil::to_sensor_sample(y);
        golden::Record r;
        r.t_us = t_us;
        for (int i = 0; i < 4; ++i) r.y[static_cast<std::size_t>(i)] = s.pressure_pa[i];
        for (std::size_t i = 0; i < 3; ++i) {
          r.y[4 + i] = s.pose[static_cast<Eigen::Index>(i)];
          r.y[7 + i] = s.rate[static_cast<Eigen::Index>(i)];
        }
        const fw::ControlOutput& o = controller.step(golden::sample_of(r), t_us);
        golden::store_outputs(o, r);
        // The ECU app on the same input, as frames (what the target's loopback test sends).
        golden::ecu_cycle(lockstep, r, step, port);
        std::copy_n(port.valve.data.begin(), port.valve.len, r.valve_cmd.begin());
        records.push_back(r);
        ++step;
        out.spool_cmd_m = o.spool_cmd_m.cast<double>();
        out.pressure_ref_pa = o.pressure_ref_pa.cast<double>();
        out.rho_hat = o.effectiveness.cast<double>();
      });
  if (!run.finite) {
    std::cerr << "sftc-golden-vectors: the run diverged\n";
    return 1;
  }
  if (port.valve_frames != records.size()) {
    std::cerr << "sftc-golden-vectors: the ECU app answered " << port.valve_frames << " of "
              << records.size() << " cycles\n";
    return 1;
  }
  std::FILE* f = std::fopen(out_path.c_str(), "wb");
  if (f == nullptr) {
    std::cerr << "sftc-golden-vectors: " << out_path << ": cannot open for writing\n";
    return 1;
  }
  golden::Header h;
  h.records = static_cast<std::uint32_t>(records.size());
  h.period_us = static_cast<std::uint32_t>(std::lround(cfg.controller.period_s * 1e6F));
  h.record_bytes = golden::kRecordBytes;
  h.seed = static_cast<std::uint32_t>(seed);
  h.law = law;
  std::uint8_t header[golden::kHeaderBytes];
  golden::write_header(h, header);
  bool ok = std::fwrite(header, sizeof header, 1, f) == 1;
  for (const auto& r : records) {
    std::uint8_t bytes[golden::kRecordBytes];
    golden::write_record(r, bytes);
    ok = ok && std::fwrite(bytes, sizeof bytes, 1, f) == 1;
  }
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::cerr << "sftc-golden-vectors: " << out_path << ": write failed\n";
    return 1;
  }
  std::cout << "sftc-golden-vectors: " << records.size() << " periods of " << scenario_name
            << " (seed " << seed << ", " << law_name << " law, " << seconds << " s) -> " << out_path
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // the command-line layer: nothing escapes main
    std::cerr << "sftc-golden-vectors: " << e.what() << "\n";
    return 1;
  }
}
