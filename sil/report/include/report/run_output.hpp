#pragma once
// What a run leaves behind: metrics.json (README "metrics.json"), trace.csv, the summary table.
#include <atomic>
#include <condition_variable>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "experiment/experiment.hpp"
#include "experiment/trace.hpp"
#include "experiment/whole_file.hpp"

namespace sftc::sil {

/// The metrics.json document of one run.
nlohmann::ordered_json metrics_json(const RunRecord& record);

/// Create `dir` and write dir/metrics.json and, if `trace` is given, dir/trace.csv (or, binary,
/// dir/trace.bin). Throws std::runtime_error naming the file on an I/O failure.
void write_run_files(const std::string& dir, const RunRecord& record, const Trace* trace,
                     bool binary_trace = false);

/// trace.csv (or, binary, trace.bin) written by a second thread while the run goes (the recorder
/// off the critical path), in constant memory: add() puts each row into a ring of kRingRows rows
/// and the writer formats them from there; a full ring makes add() wait for the writer. The file
/// is written as PATH.partial and renamed to PATH by finish(), onto nothing: whatever was at PATH
/// (an old trace, a link) is removed first; a writer destroyed without finish() removes the
/// partial file. Throws std::runtime_error naming the file, as write_run_files.
class TraceFileWriter {
 public:
  explicit TraceFileWriter(const std::string& path, bool binary = false);
  ~TraceFileWriter();
  TraceFileWriter(const TraceFileWriter&) = delete;
  TraceFileWriter& operator=(const TraceFileWriter&) = delete;
  void add(const TraceRow& row);
  /// Waits for the writer, flushes, renames the file into place; it is whole on return.
  void finish();

 private:
  /// Rows in flight (368 KiB): a few ms of a run when the writer is off its core. A larger ring
  /// costs its page faults before the first row (4096 rows: 8 % of a 10 s run's wall time).
  static constexpr std::size_t kRingRows = 1024;
  static constexpr std::size_t kWakeEvery = 256;  ///< rows between the writer's wake-ups
  /// The stream's buffer: a write per 256 KiB, not per 8 KiB (9 % of a 10 s run's wall time).
  static constexpr std::size_t kBufferBytes = std::size_t{256} << 10U;
  void write_behind();
  void write_row(const TraceRow& row);
  void stop_writer();
  std::string path_;
  bool binary_;
  std::vector<TraceRow> ring_;
  std::unique_ptr<char[]> buffer_;  ///< kBufferBytes, not cleared: the stream writes it first
  std::optional<WholeFile> file_;   ///< after buffer_, which its stream uses
  std::atomic<std::size_t> published_{0};  ///< rows added
  std::atomic<std::size_t> written_{0};    ///< rows the writer has formatted (their slots free)
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread writer_;
};

/// The stdout summary: one row per metric with value, passive value and ratio, then recovery.
void print_summary(std::ostream& out, const RunRecord& record);

}  // namespace sftc::sil
