#pragma once
// What a run leaves behind: metrics.json (README "metrics.json"), trace.csv, the summary table.
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>

#include "experiment/experiment.hpp"
#include "experiment/trace.hpp"

namespace sftc::sil {

/// The metrics.json document of one run.
nlohmann::ordered_json metrics_json(const RunRecord& record);

/// Create `dir` and write dir/metrics.json and, if `trace` is given, dir/trace.csv.
/// Throws std::runtime_error naming the file on an I/O failure.
void write_run_files(const std::string& dir, const RunRecord& record, const Trace* trace);

/// The stdout summary: one row per metric with value, passive value and ratio, then recovery.
void print_summary(std::ostream& out, const RunRecord& record);

}  // namespace sftc::sil
