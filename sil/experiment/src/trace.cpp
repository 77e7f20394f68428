#include "experiment/trace.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <sstream>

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
  // 50 columns of at most 24 characters each (sign, 17 digits, point, exponent) and a comma.
  char line[50 * 26];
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

void write_trace_csv(std::ostream& out, const Trace& trace) {
  write_trace_csv_header(out);
  for (const TraceRow& r : trace) write_trace_csv_row(out, r);
}

}  // namespace sftc::sil

namespace sftc::sil {

std::string read_trace_csv(std::istream& in, const std::string& file_name, Trace& trace) {
  std::string line;
  if (!std::getline(in, line)) return file_name + ":1: empty file, expected the trace.csv header";
  std::string expected;
  for (const auto& c : trace_columns()) expected += (expected.empty() ? "" : ",") + c;
  if (line != expected) return file_name + ":1: header differs from the trace.csv columns";
  const std::size_t width = trace_columns().size();
  std::vector<double> v(width);
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    std::size_t col = 0;
    const char* p = line.c_str();
    const char* const line_end = p + line.size();
    while (col < width) {
      // from_chars reads what to_chars (and, before it, %.17g) wrote to the same bits: the
      // shortest or a 17-digit decimal, "nan", "-nan", "inf", "-inf".
      const auto [end, ec] = std::from_chars(p, line_end, v[col++]);
      if (ec != std::errc{} || end == p)
        return file_name + ":" + std::to_string(number) + ": column " + std::to_string(col) +
               " is not a number";
      p = end;
      if (*p == ',') ++p;
    }
    if (*p != '\0')
      return file_name + ":" + std::to_string(number) + ": more columns than the header";
    TraceRow r;
    std::size_t k = 0;
    r.t_s = v[k++];
    for (double& x : r.x) x = v[k++];
    for (auto* group : {&r.spool_cmd_m, &r.rho, &r.pressure_ref_pa, &r.rho_hat, &r.road_m}) {
      for (double& x : *group) x = v[k++];
    }
    for (double& x : r.body_accel) x = v[k++];
    trace.push_back(r);
  }
  return {};
}

}  // namespace sftc::sil
