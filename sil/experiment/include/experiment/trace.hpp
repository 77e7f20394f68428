#pragma once
// One row per record period: the plant state and what the firmware did (README "trace.csv").
#include <array>
#include <iosfwd>
#include <string>
#include <vector>

namespace sftc::sil {

struct TraceRow {
  double t_s = 0;
  std::array<double, 22> x{};
  std::array<double, 4> spool_cmd_m{};
  std::array<double, 4> rho{};
  std::array<double, 4> pressure_ref_pa{};
  std::array<double, 4> rho_hat{};
  std::array<double, 4> road_m{};
  std::array<double, 3> body_accel{};  ///< z̈ [m/s²], θ̈, φ̈ [rad/s²]
};

using Trace = std::vector<TraceRow>;

/// Column names in file order.
std::vector<std::string> trace_columns();
void write_trace_csv(std::ostream& out, const Trace& trace);
/// The same file a row at a time, for a writer that streams while the run goes.
void write_trace_csv_header(std::ostream& out);
void write_trace_csv_row(std::ostream& out, const TraceRow& row);
/// trace.bin, the binary trace (`sftc-sil run --trace-format binary`), all little-endian:
///   bytes 0-7   magic "SFTCTRB1"
///   bytes 8-11  uint32 column count C (46)
///   bytes 12-15 uint32 header length H
///   H bytes     the column names, comma-separated ASCII: trace.csv's header line, no newline
///   then        rows of C IEEE-754 binary64 values in column order, to the end of the file
/// The same doubles as trace.csv, bit for bit; tools/plots read both.
inline constexpr char kTraceBinaryMagic[8] = {'S', 'F', 'T', 'C', 'T', 'R', 'B', '1'};
void write_trace_binary(std::ostream& out, const Trace& trace);
/// The same file a row at a time (write_trace_binary writes the header, then each row).
void write_trace_binary_header(std::ostream& out);
void write_trace_binary_row(std::ostream& out, const TraceRow& row);
/// Read what write_trace_binary wrote; "FILE: what" on error.
std::string read_trace_binary(std::istream& in, const std::string& file_name, Trace& trace);

/// Read what write_trace_csv wrote, exactly (each number is the shortest decimal that reads back
/// to the same double; files of earlier commits, %.17g, read to the same bits);
/// "FILE:LINE: what" on error.
std::string read_trace_csv(std::istream& in, const std::string& file_name, Trace& trace);

/// read_trace_csv a row at a time, keeping none (constant memory); read_trace_csv drives one.
class TraceCsvReader {
 public:
  TraceCsvReader(std::istream& in, std::string file_name);
  /// The next row; false at the end of the file or at an error (then error() is not empty).
  bool next(TraceRow& row);
  /// "FILE:LINE: what", or empty.
  const std::string& error() const { return error_; }

 private:
  std::istream& in_;
  std::string file_name_;
  std::string line_;
  std::string error_;
  std::size_t number_ = 1;  ///< of the line last read
  bool header_read_ = false;
};

}  // namespace sftc::sil
