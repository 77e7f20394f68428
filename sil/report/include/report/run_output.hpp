#pragma once
// What a run leaves behind: metrics.json (README "metrics.json"), trace.csv, the summary table.
#include <atomic>
#include <condition_variable>
#include <fstream>
#include <iosfwd>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "experiment/experiment.hpp"
#include "experiment/trace.hpp"

namespace sftc::sil {

/// The metrics.json document of one run.
nlohmann::ordered_json metrics_json(const RunRecord& record);

/// Create `dir` and write dir/metrics.json and, if `trace` is given, dir/trace.csv (or, binary,
/// dir/trace.bin). Throws std::runtime_error naming the file on an I/O failure.
void write_run_files(const std::string& dir, const RunRecord& record, const Trace* trace,
                     bool binary_trace = false);

/// trace.csv written by a second thread while the run goes (the recorder off the critical path):
/// add() appends each row to `trace`, reserved for `rows` so that no row moves while the writer
/// reads it, and the writer formats what is there. Past `rows` the writer stops and finish()
/// writes the rest. Throws std::runtime_error naming the file, as write_run_files.
class TraceFileWriter {
 public:
  TraceFileWriter(const std::string& path, Trace& trace, std::size_t rows);
  ~TraceFileWriter();
  TraceFileWriter(const TraceFileWriter&) = delete;
  TraceFileWriter& operator=(const TraceFileWriter&) = delete;
  void add(const TraceRow& row);
  /// Waits for the writer, writes any rest, flushes; the file is whole on return.
  void finish();

 private:
  static constexpr std::size_t kWakeEvery = 512;  ///< rows between the writer's wake-ups
  void write_behind();
  void stop_writer();
  std::string path_;
  Trace& trace_;
  std::ofstream out_;
  std::atomic<std::size_t> published_{0};
  std::size_t written_ = 0;  ///< the writer's; read by finish() after the join
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread writer_;
};

/// The stdout summary: one row per metric with value, passive value and ratio, then recovery.
void print_summary(std::ostream& out, const RunRecord& record);

}  // namespace sftc::sil
