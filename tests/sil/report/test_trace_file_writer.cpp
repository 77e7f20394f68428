// The trace written while a run goes (TraceFileWriter): the same bytes as the whole-trace writers
// however often its ring wraps, and a fresh file where an old one or a link was.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "experiment/trace.hpp"
#include "report/run_output.hpp"

using namespace sftc;
namespace fs = std::filesystem;

namespace {

/// Rows of random finite doubles of every magnitude: each column's formatting is exercised.
sil::Trace random_trace(std::size_t rows) {
  std::mt19937_64 bits(7);
  sil::Trace trace(rows);
  for (sil::TraceRow& r : trace) {
    double* v = &r.t_s;
    for (std::size_t c = 0; c < sizeof(sil::TraceRow) / sizeof(double); ++c) {
      do {
        const std::uint64_t b = bits();
        std::memcpy(&v[c], &b, sizeof b);
      } while (!std::isfinite(v[c]));
    }
  }
  return trace;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string written_by_writer(const fs::path& p, const sil::Trace& trace, bool binary) {
  sil::TraceFileWriter writer(p.string(), binary);
  for (const sil::TraceRow& r : trace) writer.add(r);
  writer.finish();
  return file_text(p);
}

fs::path fresh_dir(const char* name) {
  fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("The streamed trace is byte for byte the whole-trace writer's, across ring wraps",
          "[trace][streaming]") {
  // Property: rows handed to TraceFileWriter one at a time (five times its ring) give the file
  // write_trace_csv / write_trace_binary give for the stored trace.
  const sil::Trace trace = random_trace(5000);
  const fs::path dir = fresh_dir("sftc-trace-writer-wraps");
  std::ostringstream csv, bin;
  sil::write_trace_csv(csv, trace);
  sil::write_trace_binary(bin, trace);
  CHECK(written_by_writer(dir / "trace.csv", trace, false) == csv.str());
  CHECK(written_by_writer(dir / "trace.bin", trace, true) == bin.str());
  fs::remove_all(dir);
}

TEST_CASE("A trace written over an old file or a link is a new file; the link's target is kept",
          "[trace][streaming]") {
  // Property: an older, longer trace leaves no bytes behind, and a symbolic link at the trace's
  // path is replaced by the trace rather than written through (as the bus harness does).
  const sil::Trace trace = random_trace(10);
  const fs::path dir = fresh_dir("sftc-trace-writer-fresh");
  std::ostringstream expected;
  sil::write_trace_csv(expected, trace);
  {
    std::ofstream old(dir / "trace.csv");
    old << std::string(expected.str().size() * 3, 'x');
  }
  CHECK(written_by_writer(dir / "trace.csv", trace, false) == expected.str());

  {
    std::ofstream keep(dir / "keep.txt");
    keep << "not a trace\n";
  }
  fs::remove(dir / "trace.csv");
  fs::create_symlink(dir / "keep.txt", dir / "trace.csv");
  CHECK(written_by_writer(dir / "trace.csv", trace, false) == expected.str());
  CHECK_FALSE(fs::is_symlink(dir / "trace.csv"));
  CHECK(file_text(dir / "keep.txt") == "not a trace\n");
  fs::remove_all(dir);
}
