// trace.csv's number format: the shortest round-trip decimal (std::to_chars) must read back to
// the very doubles the earlier %.17g files did, so every trace stays bit-identical as values and
// old files read as before.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "experiment/trace.hpp"

using namespace sftc;

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
double from_bits(std::uint64_t b) {
  double v = 0;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

/// Every column of a row set to `v` (so each formatting path sees each value).
sil::TraceRow row_of(double v) {
  sil::TraceRow r;
  r.t_s = v;
  for (double& x : r.x) x = v;
  for (auto* g : {&r.spool_cmd_m, &r.rho, &r.pressure_ref_pa, &r.rho_hat, &r.road_m})
    for (double& x : *g) x = v;
  for (double& x : r.body_accel) x = v;
  return r;
}

/// The file as commits before the change wrote it: %.17g per number.
std::string old_format_csv(const std::vector<double>& values) {
  std::string s;
  const auto cols = sil::trace_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i];
  s += '\n';
  char buf[40];
  for (double v : values) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      std::snprintf(buf, sizeof buf, c == 0 ? "%.17g" : ",%.17g", v);
      s += buf;
    }
    s += '\n';
  }
  return s;
}

/// Values that stress a formatter: signed zeros, subnormals, the extremes, large and small
/// exponents, the trace's usual magnitudes, and random bit patterns over the whole range.
std::vector<double> hard_values() {
  std::vector<double> v{0.0,
                        -0.0,
                        std::numeric_limits<double>::denorm_min(),
                        -std::numeric_limits<double>::denorm_min(),
                        from_bits(0x000FFFFFFFFFFFFFULL),  // largest subnormal
                        std::numeric_limits<double>::min(),
                        std::numeric_limits<double>::max(),
                        -std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::epsilon(),
                        1.0,
                        0.1,
                        1e-3,
                        9.999999999999999e22,
                        1e23,
                        5e-324,
                        1.7976931348623157e308,
                        2.2250738585072014e-308,
                        123456789012345678.0,
                        0.30000000000000004,
                        -7.4999999999999991e-05,
                        1e15,
                        1e16,
                        1e17,
                        1e21,
                        1e22};
  std::mt19937_64 rng(20261217);
  for (int i = 0; i < 20000; ++i) {
    const double d = from_bits(rng());
    if (std::isfinite(d)) v.push_back(d);
  }
  std::uniform_real_distribution<double> small(-1e-2, 1e-2), pressure(-2.5e7, 2.5e7);
  for (int i = 0; i < 5000; ++i) {
    v.push_back(small(rng));
    v.push_back(pressure(rng));
  }
  for (int e = -330; e <= 310; ++e) v.push_back(std::pow(10.0, e) * 1.2345678901234567);
  return v;
}

sil::Trace read(const std::string& text) {
  std::istringstream in(text);
  sil::Trace t;
  const std::string error = sil::read_trace_csv(in, "trace.csv", t);
  INFO(error);
  REQUIRE(error.empty());
  return t;
}

}  // namespace

TEST_CASE("The shortest round-trip trace.csv reads back to the bits the %.17g file did",
          "[trace]") {
  // Property: for every value (signed zeros, subnormals, extremes, random bit patterns), the new
  // file and the old %.17g file read to the same 64 bits, and those are the written value's.
  const std::vector<double> values = hard_values();
  sil::Trace written;
  for (double v : values) written.push_back(row_of(v));
  std::ostringstream out;
  sil::write_trace_csv(out, written);
  const sil::Trace now = read(out.str());
  const sil::Trace before = read(old_format_csv(values));
  REQUIRE(now.size() == values.size());
  REQUIRE(before.size() == values.size());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::uint64_t want = bits(values[i]);
    if (bits(now[i].t_s) != want || bits(before[i].t_s) != want ||
        bits(now[i].body_accel[2]) != want || bits(now[i].x[21]) != want)
      ++mismatches;
  }
  CHECK(mismatches == 0);
}

TEST_CASE("NaN and infinities read back from trace.csv as they did from %.17g", "[trace]") {
  // Property: NaN (either sign) stays NaN with its sign, ±inf stays ±inf, in the new file and in
  // the old one alike (a payload was never kept: printf writes "nan").
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values{nan, -nan, inf, -inf};
  sil::Trace written;
  for (double v : values) written.push_back(row_of(v));
  std::ostringstream out;
  sil::write_trace_csv(out, written);
  const sil::Trace now = read(out.str());
  const sil::Trace before = read(old_format_csv(values));
  for (std::size_t i = 0; i < values.size(); ++i) {
    CHECK(std::isnan(now[i].t_s) == std::isnan(values[i]));
    CHECK(std::signbit(now[i].t_s) == std::signbit(values[i]));
    CHECK(bits(now[i].t_s) == bits(before[i].t_s));
    CHECK(bits(now[i].pressure_ref_pa[3]) == bits(before[i].pressure_ref_pa[3]));
    if (!std::isnan(values[i])) CHECK(now[i].t_s == values[i]);
  }
}

TEST_CASE("A trace row is never longer than the row buffer of the writer", "[trace]") {
  // Property: the longest numbers (17 significant digits, sign, 3-digit exponent) in all 46
  // columns are written whole and read back.
  const double longest = -1.2345678901234567e-300;
  sil::Trace written{row_of(longest)};
  std::ostringstream out;
  sil::write_trace_csv(out, written);
  const sil::Trace now = read(out.str());
  REQUIRE(now.size() == 1);
  CHECK(bits(now[0].body_accel[2]) == bits(longest));
}

TEST_CASE("The binary trace holds the very doubles of the csv trace", "[trace]") {
  // Property: write_trace_binary then read_trace_binary gives back every value bit for bit
  // (NaN signs and payload-free NaNs included), the same as trace.csv reads to.
  std::vector<double> values = hard_values();
  values.push_back(std::numeric_limits<double>::quiet_NaN());
  values.push_back(-std::numeric_limits<double>::infinity());
  sil::Trace written;
  for (double v : values) written.push_back(row_of(v));
  written[3].x[5] = 42.0;  // a row whose columns differ, so the column order is checked
  std::ostringstream bin;
  sil::write_trace_binary(bin, written);
  std::istringstream in(bin.str());
  sil::Trace back;
  const std::string error = sil::read_trace_binary(in, "trace.bin", back);
  INFO(error);
  REQUIRE(error.empty());
  REQUIRE(back.size() == written.size());
  std::ostringstream csv;
  sil::write_trace_csv(csv, written);
  const sil::Trace from_csv = read(csv.str());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < written.size(); ++i) {
    if (bits(back[i].t_s) != bits(written[i].t_s) || bits(back[i].x[5]) != bits(written[i].x[5]) ||
        bits(back[i].body_accel[2]) != bits(from_csv[i].body_accel[2]))
      ++mismatches;
  }
  CHECK(mismatches == 0);
  CHECK(back[3].x[5] == 42.0);
  CHECK(back[3].x[4] == written[3].x[4]);
}

TEST_CASE("A truncated binary trace is an error naming the file", "[trace]") {
  // Property: a file cut inside a row is rejected, not read short.
  sil::Trace written{row_of(1.0), row_of(2.0)};
  std::ostringstream bin;
  sil::write_trace_binary(bin, written);
  const std::string text = bin.str();
  std::istringstream in(text.substr(0, text.size() - 3));
  sil::Trace back;
  CHECK(sil::read_trace_binary(in, "trace.bin", back) == "trace.bin: a truncated row after 1 rows");
}
