// The trace written while a run goes (TraceFileWriter): the same bytes as the whole-trace writers
// however often its ring wraps, and a new file renamed into place where an old one or a link was.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../scratch_dir.hpp"
#include "experiment/trace.hpp"
#include "report/run_output.hpp"

using namespace sftc;
namespace fs = std::filesystem;

namespace {

/// Rows of random finite doubles of every magnitude: each column's formatting is exercised.
sil::Trace random_trace(std::size_t rows) {
  std::mt19937_64 bits(7);
  const auto any_finite = [&bits] {
    double x = 0.0;
    do {
      const std::uint64_t b = bits();
      std::memcpy(&x, &b, sizeof b);
    } while (!std::isfinite(x));
    return x;
  };
  sil::Trace trace(rows);
  for (sil::TraceRow& r : trace) {
    r.t_s = any_finite();
    for (double& x : r.x) x = any_finite();
    for (auto* group : {&r.spool_cmd_m, &r.rho, &r.pressure_ref_pa, &r.rho_hat, &r.road_m}) {
      for (double& x : *group) x = any_finite();
    }
    for (double& x : r.body_accel) x = any_finite();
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

/// A folder of this test process's own (two build trees may run the tests at once).
}  // namespace

TEST_CASE("The streamed trace is byte for byte the whole-trace writer's, across ring wraps",
          "[trace][streaming]") {
  // Property: rows handed to TraceFileWriter one at a time (more than five times its ring of
  // 1024 rows) give the file write_trace_csv / write_trace_binary give for the stored trace.
  const sil::Trace trace = random_trace(6000);
  const fs::path dir = test::fresh_dir("sftc-trace-writer-wraps");
  std::ostringstream csv, bin;
  sil::write_trace_csv(csv, trace);
  sil::write_trace_binary(bin, trace);
  CHECK(written_by_writer(dir / "trace.csv", trace, false) == csv.str());
  CHECK(written_by_writer(dir / "trace.bin", trace, true) == bin.str());
  fs::remove_all(dir);
}

TEST_CASE(
    "A trace is a new file renamed into place: an old file's other names and a link's "
    "target keep their bytes",
    "[trace][streaming]") {
  // Property: the trace is not the old file rewritten (a hard link to the old file keeps the old
  // bytes), a symbolic link at the path is replaced rather than written through, a folder at the
  // path is an error that keeps the folder, and no PATH.partial is left.
  const sil::Trace trace = random_trace(10);
  const fs::path dir = test::fresh_dir("sftc-trace-writer-fresh");
  std::ostringstream expected;
  sil::write_trace_csv(expected, trace);
  const std::string old_text(expected.str().size() * 3, 'x');
  {
    std::ofstream old(dir / "trace.csv");
    old << old_text;
  }
  fs::create_hard_link(dir / "trace.csv", dir / "old-name.csv");
  CHECK(written_by_writer(dir / "trace.csv", trace, false) == expected.str());
  CHECK(file_text(dir / "old-name.csv") == old_text);
  CHECK_FALSE(fs::equivalent(dir / "old-name.csv", dir / "trace.csv"));
  CHECK_FALSE(fs::exists(dir / "trace.csv.partial"));

  {
    std::ofstream keep(dir / "keep.txt");
    keep << "not a trace\n";
  }
  fs::remove(dir / "trace.csv");
  fs::create_symlink(dir / "keep.txt", dir / "trace.csv");
  CHECK(written_by_writer(dir / "trace.csv", trace, false) == expected.str());
  CHECK_FALSE(fs::is_symlink(dir / "trace.csv"));
  CHECK(file_text(dir / "keep.txt") == "not a trace\n");

  fs::create_directories(dir / "folder.csv");
  CHECK_THROWS_AS(sil::TraceFileWriter((dir / "folder.csv").string()), std::runtime_error);
  CHECK(fs::is_directory(dir / "folder.csv"));
  fs::remove_all(dir);
}

TEST_CASE("A trace is whole or absent: PATH.partial while it is written, none if never finished",
          "[trace][streaming]") {
  // Property: before finish() only PATH.partial exists; a writer destroyed without finish() (a
  // run that ended early) leaves neither PATH nor PATH.partial.
  const sil::Trace trace = random_trace(3000);
  const fs::path dir = test::fresh_dir("sftc-trace-writer-partial");
  const fs::path path = dir / "trace.csv";
  {
    sil::TraceFileWriter writer(path.string());
    for (const sil::TraceRow& r : trace) writer.add(r);
    CHECK_FALSE(fs::exists(path));
    CHECK(fs::exists(dir / "trace.csv.partial"));
  }
  CHECK_FALSE(fs::exists(path));
  CHECK_FALSE(fs::exists(dir / "trace.csv.partial"));
  fs::remove_all(dir);
}
