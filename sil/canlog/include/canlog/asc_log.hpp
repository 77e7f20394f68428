#pragma once
// Vector ASC logs as python-can's ASCWriter writes them (can/io/asc.py, python-can 4.1):
//   date Mon Jan 01 12:00:00.000 PM 2024
//   base hex  timestamps absolute
//   internal events logged
//   Begin Triggerblock Mon Jan 01 12:00:00.000 PM 2024
//      0.000000 Start of measurement
//      0.000250 1  100x            Rx   d 8 00 11 22 33 44 55 66 77
//      0.000300 1  123             Tx   r 4
//      0.000400 1  ErrorFrame
//      0.001000 CANFD   1 Rx        100                                   1 0 9 12 00 .. 0B
//               0    0     3000        0        0        0        0        0
//   End TriggerBlock
// (the CANFD line is one line: channel, direction, id, [symbolic name], BRS, ESI, DLC (hex),
// data length (decimal), the bytes, then message duration, message length, flags (hex), CRC and
// four bit-timing words). When the flags word is there it decides the kind: 0x1000 FD (without
// it a classic frame, as log2asc -f and CANoe write them), 0x2000 BRS, 0x4000 ESI, 0x10 remote.
// "timestamps relative" makes each time the gap since the previous timed line. Ids end in 'x' when
// extended; "base dec" makes ids, DLCs and bytes decimal. The channel number becomes
// LoggedFrame::iface ("1"). As CANoe writes them, classic lines may end in "Length = NS
// BitCount = N ID = DEC[x]" (checked: the ID must be the frame's), error frames in their details.
// Accepted without a frame: the header lines (the "date" text is kept: AscState::date,
// LogStats::start_date), Begin/End TriggerBlock, "Start of measurement", blank lines and "//"
// comments. Event lines (CAN n Status:..., n Statistic: ..., n SV: ..., TxRq transmit requests,
// Log trigger event, other buses) are skipped and counted (AscState::skipped_events). Any other
// line is an error naming file, line and reason.
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "canlog/candump_log.hpp"

namespace sftc::sil {

/// What the lines before a frame line said.
struct AscState {
  int base = 16;              ///< "base hex" (default) or "base dec"
  bool relative = false;      ///< "timestamps relative": each line's time is the gap since the last
  std::uint64_t last_ns = 0;  ///< the previous timed line's absolute time [ns]
  std::size_t skipped_events = 0;  ///< event lines read without a frame (Status, Statistic, ...)
  std::string date;                ///< the "date" line's text: "Mon Jan 01 12:00:00.000 PM 2024"
};

/// One line. Returns an empty string on success, else the reason; `is_frame` says whether `out`
/// now holds a frame (false for header, trigger-block, event and comment lines).
std::string parse_asc_line(std::string_view line, AscState& state, LoggedFrame& out,
                           bool& is_frame);

/// Read a whole ASC file; errors as "FILE:LINE: what", reading stops there.
bool read_asc_log(std::istream& in, const std::string& file_name, std::vector<LoggedFrame>& out,
                  std::string& error);
/// The same over text already in memory.
bool read_asc_text(std::string_view text, const std::string& file_name,
                   std::vector<LoggedFrame>& out, std::string& error);

}  // namespace sftc::sil
