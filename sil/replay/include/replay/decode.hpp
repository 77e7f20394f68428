#pragma once
// sftc-replay decode: a log's frames as physical signal values through a DBC (parsed at run time,
// sil/dbc.hpp), like `cantools decode`, as CSV:
//   wide (default)  t,<one column per DBC signal, DBC order>: one row per decoded frame, cells of
//                   signals the frame does not carry left empty
//   long            t,id,message,signal,value: one row per signal of each decoded frame
// t is in seconds since the log's first frame (or the log's own time with absolute_time), with
// the log's 6 or 9 fractional digits; values in the shortest form that reads back exactly.
// Column names are the DBC's signal names (MESSAGE.SIGNAL where a name occurs in two messages).
// Multiplexed (mN) signals appear only in frames whose multiplexer is N (wide: an empty cell,
// long: no row otherwise). With choices, a value that has a VAL_ name is that name (CSV-quoted
// when needed), as `cantools decode` prints it.
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "canlog/candump_log.hpp"
#include "canlog/dbc.hpp"
#include "canlog/frame_source.hpp"

namespace sftc::replay {

enum class CsvFormat : std::uint8_t { kWide, kLong };

struct DecodeOptions {
  CsvFormat format = CsvFormat::kWide;
  bool absolute_time = false;
  bool choices = false;  ///< a value's VAL_ name instead of the number where it has one
};

struct DecodeStats {
  std::size_t decoded = 0;
  std::size_t not_in_dbc = 0;       ///< data frames whose id the DBC does not define
  std::size_t too_short = 0;        ///< shorter than the DBC message
  std::size_t error_or_remote = 0;  ///< no payload to decode
  std::map<std::uint32_t, std::size_t> unknown_ids;
};

DecodeStats decode_log(const std::vector<sil::LoggedFrame>& log, const sil::Dbc& dbc,
                       const DecodeOptions& options, std::ostream& csv);

/// The same streaming from a source (t from its first frame, with that frame's 6 or 9 digits).
DecodeStats decode_source(sil::FrameSource& source, const sil::Dbc& dbc,
                          const DecodeOptions& options, std::ostream& csv);

/// One line for stderr about what was not decoded ("" when everything was).
std::string describe_skipped(const DecodeStats& stats);

/// Shortest decimal form of v that reads back exactly ("0.25", "640", "1e-06", "nan").
std::string format_value(double v);

}  // namespace sftc::replay
