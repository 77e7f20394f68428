// sftc-sil run: one scenario with one controller, plus the passive (and, with faults, the nominal)
// reference runs its metrics need.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "bus/bus_harness.hpp"
#include "bus/plant_link.hpp"
#include "commands.hpp"
#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "experiment/scenario_file.hpp"
#include "experiment/whole_file.hpp"
#include "plant/road_samples.hpp"
#include "report/run_output.hpp"

namespace sftc::sil {
namespace {

/// The experiment options both bus processes get, so they build the same experiment.
std::vector<std::string> child_args(const RunOptions& o, const Experiment& e) {
  char buf[40];
  // Round-trip precision: the children must build the very experiment the harness resolved.
  std::snprintf(buf, sizeof buf, "%.17g", e.scenario.duration_s);
  std::vector<std::string> a{"--scenario", o.scenario, "--controller",
                             e.controller, "--seed",   std::to_string(e.seed),
                             "--duration", buf};
  std::snprintf(buf, sizeof buf, "%.17g", o.tau_s);
  a.insert(a.end(), {"--tau", buf});
  std::snprintf(buf, sizeof buf, "%.17g", o.period_s);
  a.insert(a.end(), {"--period", buf});
  for (const auto& s : o.sets) a.insert(a.end(), {"--set", s});
  if (o.sensors) a.insert(a.end(), {"--sensors", *o.sensors});
  if (o.road) a.insert(a.end(), {"--road", *o.road});
  if (o.bypass) a.insert(a.end(), {"--bypass", *o.bypass});
  return a;
}

}  // namespace

int resolve_experiment_or_report(const RunOptions& o, Experiment& e) {
  try {
    e = resolve_experiment(o);
  } catch (const std::exception& err) {  // UsageError, ScenarioFileError
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  }
  return 0;
}

int run_command(const RunOptions& o) {
  Experiment e;
  if (const int rc = resolve_experiment_or_report(o, e); rc != 0) return rc;

  const std::string out_dir =
      o.out_dir ? *o.out_dir : "out/run/" + e.scenario.name + "-" + e.controller;
  // Constant memory in the run's duration (issue 12): no run keeps its trace. The references give
  // their metrics and ride criteria; the run's rows go to the trace writer (in process) and, with
  // faults, to the nominal reference stepped beside it for the recovery times.
  RunResult run, passive, nominal, conventional;
  std::optional<TraceFileWriter> trace_writer;  // in process: the trace written as the run goes
  std::optional<NominalComparison> comparison;
  const bool faults = e.scenario.faults.any_fault();
  // A road scenario's ride criteria are also given as ratios to the conventional car.
  const bool road = is_road_scenario(e.scenario);
  const bool binary = o.trace_format == "binary";
  // In process, the run and its references go on their own threads and share the road: each
  // step's heights are evaluated by whichever plant gets there first and read by the others
  // (RoadSamples; 10-14 % less wall time, README "Speed a user feels"). Sampling the road before
  // the runs (as a campaign cell does) would put it on the critical path. Over a process bus the
  // run's plant is sftc-plant, the references are off the critical path: no samples, and the
  // memory stays flat in the run's duration (samples take up to 16 MiB).
  const bool in_process = !o.bus || *o.bus == "inproc";
  auto road_samples = std::make_shared<plant::RoadSamples>();
  // The references stop when the command ends early (an interrupted bus run, an error): their
  // futures would otherwise hold the exit until a long run's passive car had driven all of it.
  std::atomic<bool> references_cancelled{false};
  const auto streamed = [&](RunConfig c) {
    c.on_row = [](const TraceRow&) {};
    if (in_process) c.road_samples = road_samples;
    c.cancel = &references_cancelled;
    return c;
  };
  try {
    if (in_process) start_road_samples(run_config(e), *road_samples);
    auto passive_f =
        std::async(std::launch::async, [&] { return run_in_process(streamed(passive_config(e))); });
    auto conventional_f = std::async(road ? std::launch::async : std::launch::deferred, [&] {
      return road ? run_in_process(streamed(conventional_config(e))) : RunResult{};
    });
    // Destroyed before the futures: on every way out of this block the references are told to
    // stop (after a whole run both have been waited for already).
    struct CancelOnExit {
      std::atomic<bool>& flag;
      ~CancelOnExit() { flag.store(true, std::memory_order_relaxed); }
    } cancel_on_exit{references_cancelled};
    if (o.mode == "realtime" && (!o.bus || *o.bus == "inproc")) {
      throw std::invalid_argument(
          "--mode realtime needs two processes on a bus: --bus udp:PORT or a SocketCAN interface");
    }
    if (!o.inject.empty() && (!o.bus || *o.bus == "inproc")) {
      throw std::invalid_argument(
          "--inject needs the processes on a bus: --bus udp:PORT or a SocketCAN interface");
    }
    // The recovery band needs the passive peaks: the comparison starts at the run's first row.
    const auto compare = [&](const TraceRow& row) {
      if (!faults) return;
      if (!comparison) {
        passive = passive_f.get();
        comparison.emplace(e, passive.metrics);
      }
      comparison->add(row);
    };
    if (o.bus && *o.bus != "inproc") {
      BusRunRequest request{*o.bus, child_args(o, e), out_dir, o.mode == "realtime", o.inject, {}};
      // sftc-plant writes trace.csv; the harness reads it back a row at a time, after the run.
      request.on_row = [&](const TraceRow& row) {
        if (binary && !trace_writer) trace_writer.emplace(out_dir + "/trace.bin", true);
        if (trace_writer) trace_writer->add(row);
        compare(row);
      };
      if (const int rc = run_over_bus(request, run); rc != 0) return rc;
      if (trace_writer) trace_writer->finish();
    } else {
      std::filesystem::create_directories(out_dir);
      trace_writer.emplace(out_dir + (binary ? "/trace.bin" : "/trace.csv"), binary);
      RunConfig config = run_config(e);
      config.road_samples = road_samples;
      config.on_row = [&](const TraceRow& row) {
        trace_writer->add(row);
        compare(row);
      };
      if (o.bus) {  // inproc
        WholeFile log(out_dir + "/bus.log");
        run = run_lockstep_in_process(config, &log.stream());
        log.commit();
      } else {
        run = run_in_process(config);
      }
      trace_writer->finish();
    }
    if (faults) {
      if (!comparison) {  // a run without rows
        passive = passive_f.get();
        comparison.emplace(e, passive.metrics);
      }
      run.recovery = comparison->finish(run.finite);
      nominal = comparison->nominal();
    } else {
      passive = passive_f.get();
    }
    conventional = conventional_f.get();
  } catch (
      const std::invalid_argument& err) {  // e.g. a period that is no multiple of the plant step
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  } catch (const std::runtime_error& err) {  // trace.csv could not be written
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  }

  const RunRecord record =
      make_record(e, run, passive.metrics, nullptr, {passive.ride, conventional.ride});
  const std::string& dir = out_dir;
  try {
    // The trace is written already (by sftc-plant over a process bus, else by trace_writer):
    // only metrics.json is left to write.
    write_run_files(dir, record, nullptr, binary);
    std::error_code ec;  // binary: the trace is trace.bin alone (the plant wrote the csv)
    if (binary) std::filesystem::remove(dir + "/trace.csv", ec);
    if (!binary) std::filesystem::remove(dir + "/trace.bin", ec);
  } catch (const std::exception& err) {
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  }
  print_summary(std::cout, record);
  std::cout << "wrote " << dir << (o.trace_format == "binary" ? "/trace.bin, " : "/trace.csv, ")
            << dir << "/metrics.json\n";
  if (!passive.finite) std::cerr << "warning: the passive reference run is non-finite\n";
  if (faults && !nominal.finite) std::cerr << "warning: the nominal reference run is non-finite\n";
  return record.finite ? 0 : 1;
}

}  // namespace sftc::sil
