#include "experiment/trace.hpp"

#include <array>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>
#include <utility>

#include "vehicle/vehicle_params.hpp"

namespace sftc::sil {

std::vector<std::string> trace_columns() {
  std::vector<std::string> cols{"t"};
  for (int i = 1; i <= 22; ++i) cols.push_back("x" + std::to_string(i));
  for (const char* prefix : {"u_", "rho_", "pref_", "rhohat_", "zr_"}) {
    for (const char* corner : kCornerNames) cols.push_back(std::string(prefix) + corner);
  }
  for (const char* a : {"acc_z", "acc_theta", "acc_phi"}) cols.emplace_back(a);
  return cols;
}

namespace {

/// t, x1..x22, five groups of the four corners, three body accelerations (trace_columns()).
constexpr std::size_t kTraceColumns = 1 + 22 + 5 * 4 + 3;
static_assert(sizeof(TraceRow) == kTraceColumns * sizeof(double), "a column per TraceRow value");

/// Appends `v` as the shortest decimal that reads back to the same double (std::to_chars): the
/// same values as %.17g, at a fraction of its cost. NaN and infinities as printf spells them
/// ("nan", "-nan", "inf", "-inf"), which the reader parses as before.
char* put_number(char* p, char* end, double v) {
  return std::to_chars(p, end, v).ptr;
}

}  // namespace

void write_trace_csv_header(std::ostream& out) {
  const auto cols = trace_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << '\n';
}

void write_trace_csv_row(std::ostream& out, const TraceRow& r) {
  // 46 columns of at most 24 characters each (sign, 17 digits, point, exponent) and a comma.
  char line[kTraceColumns * 26];
  char* const end = line + sizeof line;
  char* p = put_number(line, end, r.t_s);
  const auto put = [&](double v) {
    *p++ = ',';
    p = put_number(p, end, v);
  };
  for (double v : r.x) put(v);
  for (const auto* group : {&r.spool_cmd_m, &r.rho, &r.pressure_ref_pa, &r.rho_hat, &r.road_m}) {
    for (double v : *group) put(v);
  }
  for (double v : r.body_accel) put(v);
  *p++ = '\n';
  out.write(line, p - line);
}

namespace {

/// A row's values in file order (trace.csv's columns).
std::array<double, kTraceColumns> row_values(const TraceRow& r) {
  std::array<double, kTraceColumns> v{};
  std::size_t k = 0;
  v[k++] = r.t_s;
  for (double x : r.x) v[k++] = x;
  for (const auto* group : {&r.spool_cmd_m, &r.rho, &r.pressure_ref_pa, &r.rho_hat, &r.road_m}) {
    for (double x : *group) v[k++] = x;
  }
  for (double x : r.body_accel) v[k++] = x;
  return v;
}

TraceRow row_of_values(const double* v) {
  TraceRow r;
  std::size_t k = 0;
  r.t_s = v[k++];
  for (double& x : r.x) x = v[k++];
  for (auto* group : {&r.spool_cmd_m, &r.rho, &r.pressure_ref_pa, &r.rho_hat, &r.road_m}) {
    for (double& x : *group) x = v[k++];
  }
  for (double& x : r.body_accel) x = v[k++];
  return r;
}

std::string header_line() {
  std::string h;
  for (const auto& c : trace_columns()) h += (h.empty() ? "" : ",") + c;
  return h;
}

void put_u32_le(std::ostream& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v & 0xFFU), static_cast<char>((v >> 8) & 0xFFU),
                     static_cast<char>((v >> 16) & 0xFFU), static_cast<char>((v >> 24) & 0xFFU)};
  out.write(b, 4);
}

std::uint32_t get_u32_le(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

void put_f64_le(char* out, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((bits >> (8 * i)) & 0xFFU);
}

double get_f64_le(const unsigned char* b) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(b[i]) << (8 * i);
  double v = 0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace

void write_trace_binary_header(std::ostream& out) {
  static_assert(sizeof(double) == 8, "binary64");
  const std::string header = header_line();
  out.write(kTraceBinaryMagic, sizeof kTraceBinaryMagic);
  put_u32_le(out, static_cast<std::uint32_t>(kTraceColumns));
  put_u32_le(out, static_cast<std::uint32_t>(header.size()));
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
}

void write_trace_binary_row(std::ostream& out, const TraceRow& r) {
  char row[kTraceColumns * 8];
  const auto v = row_values(r);
  for (std::size_t i = 0; i < kTraceColumns; ++i) put_f64_le(row + 8 * i, v[i]);
  out.write(row, sizeof row);
}

void write_trace_binary(std::ostream& out, const Trace& trace) {
  write_trace_binary_header(out);
  for (const TraceRow& r : trace) write_trace_binary_row(out, r);
}

std::string read_trace_binary(std::istream& in, const std::string& file_name, Trace& trace) {
  unsigned char head[16];
  if (!in.read(reinterpret_cast<char*>(head), sizeof head) ||
      std::memcmp(head, kTraceBinaryMagic, sizeof kTraceBinaryMagic) != 0)
    return file_name + ": not a binary trace (no SFTCTRB1 header)";
  const std::uint32_t columns = get_u32_le(head + 8), header_bytes = get_u32_le(head + 12);
  if (columns != kTraceColumns || header_bytes > 4096)
    return file_name + ": " + std::to_string(columns) + " columns, expected " +
           std::to_string(kTraceColumns);
  std::string header(header_bytes, '\0');
  if (!in.read(header.data(), header_bytes) || header != header_line())
    return file_name + ": header differs from the trace.csv columns";
  unsigned char row[kTraceColumns * 8];
  double v[kTraceColumns];
  for (;;) {
    in.read(reinterpret_cast<char*>(row), sizeof row);
    if (in.gcount() == 0) break;
    if (in.gcount() != static_cast<std::streamsize>(sizeof row))
      return file_name + ": a truncated row after " + std::to_string(trace.size()) + " rows";
    for (std::size_t i = 0; i < kTraceColumns; ++i) v[i] = get_f64_le(row + 8 * i);
    trace.push_back(row_of_values(v));
  }
  return {};
}

void write_trace_csv(std::ostream& out, const Trace& trace) {
  write_trace_csv_header(out);
  for (const TraceRow& r : trace) write_trace_csv_row(out, r);
}

}  // namespace sftc::sil

namespace sftc::sil {

TraceCsvReader::TraceCsvReader(std::istream& in, std::string file_name)
    : in_(in), file_name_(std::move(file_name)) {}

bool TraceCsvReader::next(TraceRow& r) {
  if (!error_.empty()) return false;
  if (!header_read_) {
    header_read_ = true;
    if (!std::getline(in_, line_)) {
      error_ = file_name_ + ":1: empty file, expected the trace.csv header";
      return false;
    }
    if (line_ != header_line()) {
      error_ = file_name_ + ":1: header differs from the trace.csv columns";
      return false;
    }
  }
  if (!std::getline(in_, line_)) return false;
  ++number_;
  double v[kTraceColumns];
  std::size_t col = 0;
  const char* p = line_.c_str();
  const char* const line_end = p + line_.size();
  while (col < kTraceColumns) {
    // from_chars reads what to_chars (and, before it, %.17g) wrote to the same bits: the
    // shortest or a 17-digit decimal, "nan", "-nan", "inf", "-inf".
    const auto [end, ec] = std::from_chars(p, line_end, v[col++]);
    if (ec != std::errc{} || end == p) {
      error_ = file_name_ + ":" + std::to_string(number_) + ": column " + std::to_string(col) +
               " is not a number";
      return false;
    }
    p = end;
    if (*p == ',') ++p;
  }
  if (*p != '\0') {
    error_ = file_name_ + ":" + std::to_string(number_) + ": more columns than the header";
    return false;
  }
  r = row_of_values(v);
  return true;
}

std::string read_trace_csv(std::istream& in, const std::string& file_name, Trace& trace) {
  TraceCsvReader reader(in, file_name);
  TraceRow row;
  while (reader.next(row)) trace.push_back(row);
  return reader.error();
}

}  // namespace sftc::sil
