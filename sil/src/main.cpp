// sftc-sil: plant and firmware core in one process (run), the plant alone (plant), campaigns.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "sil/controller_config.hpp"
#include "sil/metrics.hpp"
#include "sil/simulation.hpp"

using namespace sftc;

int main(int argc, char** argv) {
  CLI::App app{"suspension-ftc SIL runner"};
  app.require_subcommand(1);
  auto* run = app.add_subcommand("run", "plant + firmware core in one process");
  std::string scenario_name = "nominal", controller_name = "apid-smc";
  std::uint64_t seed = 1;
  double tau = 1.0 / 30.0;
  std::optional<double> duration;
  std::vector<std::string> sets;
  run->add_option("--scenario", scenario_name, "built-in name");
  run->add_option("--controller", controller_name, "passive|smc|apid-smc");
  run->add_option("--seed", seed);
  run->add_option("--tau", tau);
  run->add_option("--duration", duration);
  run->add_option("--set", sets, "key=value");
  CLI11_PARSE(app, argc, argv);

  auto sc = sil::builtin_scenario(scenario_name);
  if (!sc) { std::cerr << "unknown scenario\n"; return 2; }
  if (duration) sc->duration_s = *duration;
  fw::ControllerKind kind{};
  if (!sil::parse_controller_kind(controller_name, kind)) return 2;
  auto make = [&](fw::ControllerKind k) {
    sil::RunConfig cfg;
    cfg.scenario = *sc;
    cfg.seed = seed;
    cfg.controller = sil::default_controller_params(k, tau);
    for (const auto& s : sets) {
      const auto eq = s.find('=');
      const auto err = sil::set_controller_param(cfg.controller, s.substr(0, eq), s.substr(eq + 1));
      if (!err.empty()) { std::cerr << err << "\n"; std::exit(2); }
    }
    return cfg;
  };
  const auto res = sil::run_in_process(make(kind));
  const auto pas = sil::run_in_process(make(fw::ControllerKind::kPassive));
  const auto m = sil::compute_metrics(res.trace);
  const auto p = sil::compute_metrics(pas.trace);
  std::printf("finite=%d\n", res.finite ? 1 : 0);
  std::printf("rms ratio heave %.3f pitch %.3f roll %.3f acc %.3f %.3f %.3f\n", m.heave.rms / p.heave.rms,
              m.pitch.rms / p.pitch.rms, m.roll.rms / p.roll.rms, m.acc_heave.rms / p.acc_heave.rms,
              m.acc_pitch.rms / p.acc_pitch.rms, m.acc_roll.rms / p.acc_roll.rms);
  std::printf("peak ratio heave %.3f pitch %.3f roll %.3f\n", m.heave.peak / p.heave.peak,
              m.pitch.peak / p.pitch.peak, m.roll.peak / p.roll.peak);
  std::printf("passive rms heave %.4g pitch %.4g roll %.4g acc %.4g %.4g %.4g\n", p.heave.rms, p.pitch.rms,
              p.roll.rms, p.acc_heave.rms, p.acc_pitch.rms, p.acc_roll.rms);
  return 0;
}
