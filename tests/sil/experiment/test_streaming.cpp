// Streaming runs (issue 12): the rows, metrics and recovery times a run gives a row at a time, in
// constant memory, against those of the stored traces.
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>

#include "experiment/experiment.hpp"
#include "experiment/metrics.hpp"
#include "experiment/simulation.hpp"
#include "experiment/trace.hpp"

using namespace sftc;

namespace {

constexpr double kTau_s = 1.0 / 30.0;
constexpr double kPeriod_s = 1e-3;
constexpr std::uint64_t kSeed = 3;

sil::Experiment experiment(const std::string& scenario, double duration_s) {
  sil::Scenario s = *sil::builtin_scenario(scenario);
  s.duration_s = duration_s;
  return sil::make_experiment(s, "apid-smc", kSeed, kTau_s, kPeriod_s, {});
}

bool same_metrics(const sil::Metrics& a, const sil::Metrics& b) {
  for (const sil::MetricAxis& axis : sil::metric_axes()) {
    if ((a.*axis.member).rms != (b.*axis.member).rms) return false;
    if ((a.*axis.member).peak != (b.*axis.member).peak) return false;
  }
  return true;
}

bool same_rows(const sil::Trace& a, const sil::Trace& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].t_s != b[k].t_s || a[k].x != b[k].x || a[k].spool_cmd_m != b[k].spool_cmd_m ||
        a[k].body_accel != b[k].body_accel)
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE("A streamed run hands out the stored run's rows and metrics and keeps none",
          "[metrics][streaming]") {
  // Property: with on_row the run keeps no row, gives every row of the stored run bit for bit,
  // and its online metrics are the batch metrics of the stored trace, to the last bit.
  const sil::RunConfig stored_config = sil::run_config(experiment("synchronous-faults", 3.0));
  const sil::RunResult stored = sil::run_in_process(stored_config);
  sil::Trace handed;
  sil::RunConfig streamed_config = stored_config;
  streamed_config.on_row = [&](const sil::TraceRow& row) { handed.push_back(row); };
  const sil::RunResult streamed = sil::run_in_process(streamed_config);
  CHECK(streamed.trace.empty());
  CHECK(streamed.rows == stored.trace.size());
  CHECK(same_rows(handed, stored.trace));
  CHECK(same_metrics(streamed.metrics, sil::compute_metrics(stored.trace)));
  CHECK(same_metrics(stored.metrics, sil::compute_metrics(stored.trace)));
}

TEST_CASE("The recovery times computed beside the run equal those of the two stored traces",
          "[metrics][streaming]") {
  // Property: NominalComparison, fed the run's rows one at a time, gives recovery_times of the
  // stored run and nominal traces exactly, for a scenario that recovers and one that does not.
  for (const char* scenario : {"synchronous-faults", "fault-rl"}) {
    CAPTURE(scenario);
    const sil::Experiment e = experiment(scenario, 6.0);
    const sil::RunResult run = sil::run_in_process(sil::run_config(e));
    const sil::RunResult nominal = sil::run_in_process(sil::nominal_config(e));
    const sil::Metrics passive = sil::run_in_process(sil::passive_config(e)).metrics;
    sil::NominalComparison comparison(e, passive);
    for (const sil::TraceRow& row : run.trace) comparison.add(row);
    const sil::Recovery online = comparison.finish(run.finite);
    const sil::Recovery batch = sil::recovery_times(run.trace, nominal.trace, passive);
    CHECK(online.heave == batch.heave);
    CHECK(online.pitch == batch.pitch);
    CHECK(online.roll == batch.roll);
    CHECK(comparison.nominal().rows == nominal.trace.size());
  }
}

TEST_CASE("Recovery needs equally long runs: a run cut short never recovers",
          "[metrics][streaming]") {
  // Property: as make_record with traces of unequal length, a comparison fed fewer rows than the
  // nominal run has gives no recovery time on any axis.
  const sil::Experiment e = experiment("synchronous-faults", 6.0);
  const sil::RunResult run = sil::run_in_process(sil::run_config(e));
  sil::NominalComparison comparison(e, sil::run_in_process(sil::passive_config(e)).metrics);
  for (std::size_t k = 0; k + 1 < run.trace.size(); ++k) comparison.add(run.trace[k]);
  const sil::Recovery r = comparison.finish(run.finite);
  CHECK_FALSE(r.heave);
  CHECK_FALSE(r.pitch);
  CHECK_FALSE(r.roll);
}

TEST_CASE("The trace reader gives a row at a time what read_trace_csv reads",
          "[trace][streaming]") {
  // Property: TraceCsvReader reads back every row written, to the same doubles, and names the
  // line of a bad row.
  const sil::Trace trace = sil::run_in_process(sil::run_config(experiment("nominal", 0.2))).trace;
  std::stringstream csv;
  sil::write_trace_csv(csv, trace);
  sil::TraceCsvReader reader(csv, "trace.csv");
  sil::Trace read;
  sil::TraceRow row;
  while (reader.next(row)) read.push_back(row);
  CHECK(reader.error().empty());
  CHECK(same_rows(read, trace));
  std::stringstream bad(csv.str().substr(0, csv.str().find('\n') + 1) + "1,2,x\n");
  sil::TraceCsvReader bad_reader(bad, "bad.csv");
  CHECK_FALSE(bad_reader.next(row));
  CHECK(bad_reader.error() == "bad.csv:2: column 3 is not a number");
}

TEST_CASE("A cancelled run stops at its next control period, and only when cancelled",
          "[streaming]") {
  // Property: a run whose cancel flag is raised from its rows' callback (as another thread would)
  // makes no row after the next control period; a flag that stays down changes nothing.
  const sil::RunConfig base = sil::run_config(experiment("nominal", 2.0));
  std::atomic<bool> cancel{false};
  std::size_t rows = 0;
  sil::RunConfig config = base;
  config.cancel = &cancel;
  config.on_row = [&](const sil::TraceRow& row) {
    ++rows;
    if (row.t_s >= 0.5) cancel.store(true);
  };
  const sil::RunResult stopped = sil::run_in_process(config);
  const auto rows_by_half_s = static_cast<std::size_t>(0.5 / base.record_period_s) + 1;
  const auto rows_per_period = static_cast<std::size_t>(
      std::lround(static_cast<double>(base.controller.period_s) / base.record_period_s));
  CHECK(stopped.rows == rows);
  CHECK(rows >= rows_by_half_s);
  CHECK(rows <= rows_by_half_s + rows_per_period);
  std::atomic<bool> never{false};
  sil::RunConfig uncancelled = base;
  uncancelled.cancel = &never;
  const std::size_t whole = sil::run_in_process(base).rows;
  CHECK(sil::run_in_process(uncancelled).rows == whole);
  CHECK(whole > 3 * rows);
}
