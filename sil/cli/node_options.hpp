#pragma once
// The command line the sftc-ecu and sftc-plant processes share with `sftc-sil run`, so that the
// harness hands both children the same experiment.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <string>

#include "commands.hpp"

namespace sftc::sil {

/// A whole number in 0..2^64-1, digits only: "-1" does not wrap, 2^64 does not clamp.
inline bool parse_u64(const std::string& text, std::uint64_t& value) {
  if (text.empty() || text[0] < '0' || text[0] > '9') return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc{} && end == text.data() + text.size();
}
inline const CLI::Validator kU64Check(
    [](std::string& text) {
      std::uint64_t v = 0;
      return parse_u64(text, v) ? std::string() : "expects a whole number in 0..2^64-1";
    },
    "UINT64");

/// CLI11_PARSE for the bus processes: usage errors exit 2 (their help says so), --help 0.
#define SFTC_NODE_PARSE(app, argc, argv) \
  try {                                  \
    (app).parse((argc), (argv));         \
  } catch (const CLI::ParseError& e) {   \
    return (app).exit(e) == 0 ? 0 : 2;   \
  }

struct NodeOptions {
  RunOptions run;
  std::string bus;
  std::string controller, out_dir;
  std::string seed;
  double duration = 0;
  std::uint32_t session = 0;  ///< the harness's run id on a udp bus (0: none)
  CLI::Option* o_controller = nullptr;
  CLI::Option* o_seed = nullptr;
  CLI::Option* o_duration = nullptr;
  CLI::Option* o_out = nullptr;
  std::string sensors;
  CLI::Option* o_sensors = nullptr;
  std::string road;
  std::string bypass;
  CLI::Option* o_bypass = nullptr;
  CLI::Option* o_road = nullptr;

  void add_to(CLI::App& app) {
    app.add_option("--bus", bus, "vcan0 (a SocketCAN interface), udp:PORT or inproc")->required();
    app.add_option("--scenario", run.scenario, "built-in scenario name or TOML file")->required();
    o_controller = app.add_option("--controller", controller, "controller variant");
    o_seed = app.add_option("--seed", seed, "seed of the uncertain parameters (0..2^64-1)")
                 ->check(kU64Check);
    o_duration = app.add_option("--duration", duration, "simulated time [s] (<= 600)");
    app.add_option("--session", session,
                   "udp: the run's session id (sftc-sil run picks one); datagrams of any other "
                   "session are dropped and counted (0: untagged)");
    app.add_option("--tau", run.tau_s, "spool time constant [s]");
    app.add_option("--period", run.period_s, "control period [s]");
    app.add_option("--set", run.sets, "controller parameter override key=value");
    o_out = app.add_option("--out", out_dir, "output folder");
    o_sensors = app.add_option("--sensors", sensors,
                               "off or datasheet (sensor noise; default: the scenario's)");
    o_road = app.add_option("--road", road, "the road, as sftc-sil run --road");
    o_bypass = app.add_option("--bypass", bypass, "on or off, as sftc-sil run --bypass");
  }
  /// Copies what was given into `run` (call after parsing).
  void finish() {
    if (*o_controller) run.controller = controller;
    if (*o_seed) {
      std::uint64_t v = 0;
      parse_u64(seed, v);
      run.seed = v;
    }
    if (*o_duration) run.duration_s = duration;
    if (*o_out) run.out_dir = out_dir;
    if (*o_sensors) run.sensors = sensors;
    if (*o_road) run.road = road;
    if (*o_bypass) run.bypass = bypass;
  }
};

}  // namespace sftc::sil
