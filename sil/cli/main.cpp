// sftc-sil: plant and firmware core in one process (run), the plant alone (plant), campaigns.
// This file is only the command line; the subcommands live in run_command.cpp, plant_cli.cpp and
// campaign.cpp.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include "campaign/campaign_file.hpp"
#include "commands.hpp"
#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/scenario.hpp"
#include "experiment/scenario_file.hpp"
#include "guarded_main.hpp"
#include "node_options.hpp"

using namespace sftc::sil;

namespace {

std::string scenario_names() {
  std::string s;
  for (const char* const* n = builtin_scenario_names(); *n != nullptr; ++n)
    s += (s.empty() ? "" : ", ") + std::string(*n);
  s += "; road scenarios:";
  for (const char* const* n = builtin_road_scenario_names(); *n != nullptr; ++n)
    s += " " + std::string(*n);
  return s;
}

std::string wrapped(const std::vector<std::string>& items, const std::string& indent) {
  std::string out, line = indent;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string item = items[i] + (i + 1 < items.size() ? "," : "");
    if (line.size() + item.size() + 1 > 100 && line.size() > indent.size()) {
      out += line + "\n";
      line = indent;
    }
    line += (line.size() > indent.size() ? " " : "") + item;
  }
  return out + line;
}

const char* const kExitCodes =
    "Exit status: 0 ok, 1 a run went non-finite (diverged; outputs still written), 2 usage or "
    "input error.";

std::string run_footer() {
  return "Built-in scenarios: " + scenario_names() + ".\nScenario file (TOML) keys:\n" +
         wrapped(scenario_file_keys(), "  ") + "\n\nControllers: " + controller_variant_list() +
         " (apid-smc = the product law with fault handling; apid-smc-realloc = rho-hat "
         "re-allocation only;"
         " apid-smc-nofa = the paper's law with the ECU guards, no fault handling; passive = "
         "locked struts (paper's passive), u = 0 with closed spools; conventional = the same car "
         "with its actuators removed, springs and dampers only).\n"
         "Controller parameter keys (--set key=value, [gains] in a scenario file):\n" +
         wrapped(controller_param_keys(), "  ") + "\n\n" + run_limits_help() +
         "\n\nOutputs: DIR/trace.csv (every 1 ms), DIR/metrics.json; summary table on stdout.\n" +
         kExitCodes;
}

int run(int argc, char** argv) {
  CLI::App app{
      "suspension-ftc SIL runner: the 22-state plant and the firmware core in one process"};
  app.require_subcommand(1);
  app.footer(std::string("Run `sftc-sil SUBCOMMAND --help` for each subcommand.\n") + kExitCodes);

  RunOptions run;
  std::string controller, out_dir;
  std::uint64_t seed = 1;
  double duration = 0;
  auto* r = app.add_subcommand(
      "run", "one scenario with one controller (plus its passive/nominal references)");
  r->add_option("--scenario", run.scenario, "built-in scenario name or TOML scenario file")
      ->required();
  auto* o_controller =
      r->add_option("--controller", controller,
                    controller_variant_list() + " (required unless the file names one)");
  auto* o_seed = r->add_option("--seed", seed,
                               "seed of the uncertain parameters (default: the file's, else 1)")
                     ->check(kU64Check);
  auto* o_duration =
      r->add_option("--duration", duration, "simulated time [s] (default: the scenario's, 10)");
  r->add_option("--tau", run.tau_s,
                "spool time constant [s], plant nominal and controller (default 1/30)");
  r->add_option("--period", run.period_s, "control period [s] (default 1e-3; 1e-4 = the paper's)");
  auto* o_out =
      r->add_option("--out", out_dir, "output folder (default out/run/<scenario>-<controller>)");
  r->add_option("--set", run.sets, "controller parameter override key=value (repeatable)");
  r->add_option(
       "--mode", run.mode,
       "lockstep (default: the plant owns simulated time, as fast as the pair runs) or "
       "realtime (both processes on the wall clock; DIR/ecu_timing.json, DIR/bus_latency.json)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  r->add_option(
      "--inject", run.inject,
      "fault between plant and ECU through sftc-can-proxy, repeatable: KIND:MESSAGE@FIRST[-LAST] "
      "(KIND drop|crc|repeat|jump|range|delay; MESSAGE sensors|sync|command|status; frame "
      "indices)");
  r->add_option("--sensors", run.sensors,
                "sensor emulation: off or datasheet (noise of a production sensor set, README "
                "\"Sensor emulation\"); default: the scenario's [sensors], else off")
      ->check(CLI::IsMember({"off", "datasheet"}));
  r->add_option("--road", run.road,
                "replace the scenario's road: TYPE[:CLASS][,key=value...] with the [road] keys, "
                "e.g. iso8608:C, iso8608:D,speed_mps=30, bump,height_m=0.08,track=left, "
                "profile,file=road.csv (any road but paper turns bump stops and tyre lift-off on)");
  r->add_option("--trace-format", run.trace_format,
                "csv (default: DIR/trace.csv) or binary (DIR/trace.bin: the same doubles, 8 bytes "
                "each; format in sil/experiment/include/experiment/trace.hpp, read by tools/plots)")
      ->check(CLI::IsMember({"csv", "binary"}));
  r->add_option("--bypass", run.bypass,
                "a bypass valve per actuator (README \"The plant's bypass\"): on or off; default: "
                "the scenario's plant.bypass, else off (the paper's car)")
      ->check(CLI::IsMember({"on", "off"}));
  r->add_option("--bus", run.bus,
                "run over CAN in lockstep: 'inproc' (in-memory bus, every signal through the DBC "
                "codec), 'udp:PORT' (sftc-plant and sftc-ecu over the loopback transport) or a "
                "SocketCAN interface (vcan0); frames logged to DIR/bus.log as candump -L; without "
                "it the direct run");
  r->footer(run_footer());

  PlantCliOptions plant;
  std::string valves;
  bool no_road = false;
  auto* p =
      app.add_subcommand("plant", "the plant alone, open loop, nominal vehicle, from a valve CSV");
  auto* o_valves =
      p->add_option("--valves", valves,
                    "CSV with header t,u_fr,u_fl,u_rr,u_rl (spool commands [m], zero-order hold "
                    "at each RK4 step start; zero before the first row); omit for u = 0");
  p->add_flag("--no-road", no_road, "road heights identically zero");
  p->add_option("--duration", plant.duration_s, "simulated time [s] (default 1)");
  p->add_option("--tau", plant.tau_s, "spool time constant [s] (default 1/30)");
  p->add_option("--step", plant.step_s, "RK4 step [s] (default 1e-4)");
  p->add_option("--out", plant.out_dir, "output folder (default out/plant)");
  p->footer(
      "Writes DIR/trace.csv: columns t,x1,...,x22, one row per 1 ms (the state after round(t/h) "
      "steps), "
      "%.17g.\nSame conventions as tests/plant/reference/plant_reference.py.\n" +
      std::string(kExitCodes));

  CampaignOptions campaign;
  int seeds = 0;
  std::string campaign_file, shard;
  auto* c = app.add_subcommand(
      "campaign",
      "a campaign file, or every controller x built-in scenario (x seeds): in parallel, shards, "
      "Slurm; campaign.sqlite and report.md");
  auto* o_file = c->add_option("CAMPAIGN.toml", campaign_file,
                               "campaign file (README \"Campaigns\"); without it the flags below");
  c->add_option("--out", campaign.out_dir,
                "output folder (default out/campaign; a new campaign replaces its runs/ and "
                "results/)");
  auto* o_shard = c->add_option("--shard", shard,
                                "K/N: run only shard K of N (the cells whose index is K-1 mod N)");
  c->add_flag("--resume", campaign.resume,
              "keep the results in --out and run only the runs that have none");
  bool no_progress = false;
  c->add_flag("--no-progress", no_progress, "no progress line even on a terminal");
  c->add_flag("--slurm", campaign.slurm,
              "run the shards as one Slurm job array (sbatch), wait, merge and report; the same "
              "command again resumes");
  c->add_option("--partition", campaign.partition, "--slurm: the partition");
  c->add_option("--tasks", campaign.tasks,
                "--slurm: array tasks = shards (default: about 100 runs each)");
  c->add_option("--time", campaign.time_limit,
                "--slurm: time limit per array task (sbatch --time)");
  c->add_flag("--emit-only", campaign.emit_only,
              "--slurm: only write DIR/slurm/campaign.sbatch and print the sbatch line");
  auto* o_seeds =
      c->add_option("--seeds", seeds,
                    "seeds 1..N per seeded scenario (default 50 for "
                    "synchronous-faults, 3 road seeds for the ISO roads, 10 for the others)");
  c->add_option("--scenarios", campaign.scenarios,
                "only these built-in scenarios (comma-separated or "
                "repeated; nominal always runs)")
      ->delimiter(',');
  c->add_option("--controllers", campaign.controllers,
                "only these controllers (passive always runs)")
      ->delimiter(',');
  c->add_flag("--roads", campaign.roads,
              "add every built-in road scenario (iso-a-10 ... bump-left-10; 3 road seeds, "
              "--seeds overrides) to the paper's, or to --scenarios");
  c->add_option("--jobs", campaign.jobs, "worker threads (default: hardware concurrency)");
  c->add_option("--tau", campaign.tau_s, "spool time constant [s] (default 1/30)");
  c->add_option("--period", campaign.period_s, "control period [s] (default 1e-3)");
  c->add_flag("--quick", campaign.quick, "3 seeds per uncertain scenario")->excludes(o_seeds);
  bool no_plots = false;
  c->add_flag("--no-plots", no_plots, "do not run tools/plots/plot_figures.py");
  c->add_flag("--require-plots", campaign.require_plots, "exit 3 if the plots fail");
  c->add_flag("--no-traces", campaign.no_traces,
              "write no trace.csv (the flags keep seed 0 and 1's for the plots' time series, a "
              "file its [keep] traces)");
  CampaignMergeOptions merge;
  bool merge_no_plots = false;
  auto* m = c->add_subcommand("merge",
                              "assemble the results of shard folders into one campaign.sqlite "
                              "and report.md (the same report as one machine's run)");
  m->add_option("DIR", merge.dirs, "campaign folders (of the same campaign)")->required();
  m->add_option("--out", merge.out_dir, "where campaign.sqlite and report.md go")->required();
  m->add_flag("--no-plots", merge_no_plots, "do not run tools/plots/plot_figures.py");
  m->add_flag("--require-plots", merge.require_plots, "exit 3 if the plots fail");
  c->footer(
      campaign_file_keys_help() + "\n" + "Controllers: " + controller_variant_list() +
      ". Scenarios: " + scenario_names() +
      ".\nWrites DIR/plan.json (the runs), DIR/runs/<run id>/{metrics.json, trace.csv (the flags: "
      "seed 1 and deterministic runs, seed-0; a file: [keep] traces)}, "
      "DIR/results/shard-K-of-N.sqlite, DIR/campaign.sqlite, DIR/report.md and, via "
      "plot_figures.py (SFTC_PLOT_SCRIPT overrides its path), DIR/figs/. Run ids: "
      "controller/scenario/seed-N[/key=value,...].\n"
      "Exit status: 0 all runs finite, 1 some run non-finite (report still written), 2 usage or "
      "I/O "
      "error, 3 --require-plots and the plots failed, 130 interrupted (add --resume to finish).");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  // The command-line layer is where exceptions stop: a bad --out (/proc/x, a file) or a full
  // disk is a message and an exit status, never an abort.
  try {
    if (r->parsed()) {
      if (*o_controller) run.controller = controller;
      if (*o_seed) run.seed = seed;
      if (*o_duration) run.duration_s = duration;
      if (*o_out) run.out_dir = out_dir;
      return run_command(run);
    }
    if (p->parsed()) {
      if (*o_valves) plant.valves = valves;
      plant.road = !no_road;
      return plant_command(plant);
    }
    if (m->parsed()) {
      merge.plots = !merge_no_plots;
      return campaign_merge_command(merge);
    }
    if (*o_seeds) campaign.seeds = seeds;
    if (*o_file) campaign.file = campaign_file;
    if (*o_shard) {
      unsigned k = 0, n = 0;
      char tail = 0;
      if (std::sscanf(shard.c_str(), "%u/%u%c", &k, &n, &tail) != 2 || k < 1 || k > n) {
        std::cerr << "error: --shard expects K/N with 1 <= K <= N, got '" << shard << "'\n";
        return 2;
      }
      campaign.shard_k = k;
      campaign.shard_n = n;
    }
    campaign.plots = !no_plots;
    campaign.progress = !no_progress;
    return campaign_command(campaign);
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "error: " << e.path1().string() << ": " << e.code().message() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory (a run longer than this machine can hold?)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return sftc::sil::guarded_main("sftc-sil", run, argc, argv);
}
