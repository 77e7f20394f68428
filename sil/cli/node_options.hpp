#pragma once
// The command line the sftc-ecu and sftc-plant processes share with `sftc-sil run`, so that the
// harness hands both children the same experiment.
#include <CLI/CLI.hpp>
#include <string>

#include "commands.hpp"

namespace sftc::sil {

struct NodeOptions {
  RunOptions run;
  std::string bus;
  std::string controller, out_dir;
  std::uint64_t seed = 1;
  double duration = 0;
  CLI::Option* o_controller = nullptr;
  CLI::Option* o_seed = nullptr;
  CLI::Option* o_duration = nullptr;
  CLI::Option* o_out = nullptr;
  std::string sensors;
  CLI::Option* o_sensors = nullptr;
  std::string road;
  CLI::Option* o_road = nullptr;

  void add_to(CLI::App& app) {
    app.add_option("--bus", bus, "vcan0 (a SocketCAN interface), udp:PORT or inproc")->required();
    app.add_option("--scenario", run.scenario, "built-in scenario name or TOML file")->required();
    o_controller = app.add_option("--controller", controller, "controller variant");
    o_seed = app.add_option("--seed", seed, "seed of the uncertain parameters");
    o_duration = app.add_option("--duration", duration, "simulated time [s]");
    app.add_option("--tau", run.tau_s, "spool time constant [s]");
    app.add_option("--period", run.period_s, "control period [s]");
    app.add_option("--set", run.sets, "controller parameter override key=value");
    o_out = app.add_option("--out", out_dir, "output folder");
    o_sensors = app.add_option("--sensors", sensors,
                               "off or datasheet (sensor noise; default: the scenario's)");
    o_road = app.add_option("--road", road, "the road, as sftc-sil run --road");
  }
  /// Copies what was given into `run` (call after parsing).
  void finish() {
    if (*o_controller) run.controller = controller;
    if (*o_seed) run.seed = seed;
    if (*o_duration) run.duration_s = duration;
    if (*o_out) run.out_dir = out_dir;
    if (*o_sensors) run.sensors = sensors;
    if (*o_road) run.road = road;
  }
};

}  // namespace sftc::sil
