#pragma once
// candump -L log lines, as can-utils (candump, canplayer, log2asc) and python-can's
// CanutilsLogReader/Writer use them:
//   (SEC.FRAC) IFACE FRAME [R|T]
//   SEC.FRAC  seconds with 6 (us) or 9 (ns) fractional digits
//   FRAME     ID#DATA       classic data frame: ID 3 hex digits (standard) or 8 (extended);
//                           an 8-digit ID with CAN_ERR_FLAG (0x20000000) is an error frame
//             ID#R, ID#Rn   classic remote frame, n = requested length 0..8
//             ID##FDATA     CAN FD, F = flags nibble: 1 BRS, 2 ESI, 4 FDF (newer kernels)
//             DATA          hex byte pairs, optionally separated by '.'
//             ID#DATA_D, ID#R8_D  8 bytes with a raw DLC D = 9..F (len8_dlc, kept in raw_dlc)
//   R|T       direction (received / transmitted), written by newer can-utils and python-can
// Lines whose first non-blank character is '#' are comments; blank lines are skipped; candump -d's
// "DROPCOUNT: dropped N CAN frames ..." lines are skipped (as canplayer does) and counted in
// LogStats. CAN XL frames (ID###...) are refused by name. Every other line is a frame or an error.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can_frame.hpp"

namespace sftc::sil {

enum class Direction : std::uint8_t { kNone, kRx, kTx };

/// One frame of a log (candump or ASC), with where and when it was seen.
struct LoggedFrame {
  std::uint64_t time_ns = 0;     ///< log timestamp [ns]
  std::uint8_t time_digits = 6;  ///< fractional digits it was written with: 6 (us) or 9 (ns)
  std::string iface;             ///< candump interface name; ASC: the channel number
  Direction direction = Direction::kNone;
  hal::CanFrame frame{};     ///< frame.timestamp_us = time_ns / 1000
  std::uint8_t raw_dlc = 0;  ///< classic 8-byte frame's raw DLC 9..15 (len8_dlc), else 0
  std::uint64_t time_us() const { return time_ns / 1000U; }
};

/// What a reader passed over without a frame (reported, never an error).
struct LogStats {
  std::size_t dropcount_lines = 0;   ///< candump -d "DROPCOUNT:" lines
  std::uint64_t dropped_frames = 0;  ///< the frames those lines say the recorder lost
  std::size_t skipped_events = 0;  ///< ASC/TRC event lines (Status, Statistic, ...) without a frame
  std::size_t unknown_objects = 0;  ///< BLF objects of a type this reader does not turn into frames
  std::string start_date;  ///< the header's start as written: ASC "date" line, TRC $STARTTIME/Start
};

/// CAN_ERR_FLAG of SocketCAN: in an 8-digit candump id it marks an error frame.
constexpr std::uint32_t kCanErrFlag = 0x20000000U;

/// The FRAME field alone, e.g. "123#0011AABB", "01ABCDEF##1001122", "123#R4", "20000080#".
std::string format_candump_frame(const hal::CanFrame& frame);

/// One log line without the newline, e.g. "(0000000001.000250) vcan0 123#0011AABB".
std::string format_candump_line(std::uint64_t time_us, const std::string& iface,
                                const hal::CanFrame& frame);
/// The same from a logged frame: 6 or 9 fractional digits as it was read, the direction if known.
std::string format_candump_line(const LoggedFrame& frame);

/// Parse one frame line (no comment, not blank); returns an empty string on success, else what
/// is wrong with it (out is then unspecified).
std::string parse_candump_line(std::string_view line, LoggedFrame& out);

/// True for the lines a candump reader skips: blank, or a '#' comment.
bool is_candump_comment_or_blank(std::string_view line);

/// Read a whole log. Any malformed line is an error "FILE:LINE: what" in `error`; reading stops
/// there (frames before it stay in `out`).
bool read_candump_log(std::istream& in, const std::string& file_name, std::vector<LoggedFrame>& out,
                      std::string& error);

/// The same over text already in memory.
bool read_candump_text(std::string_view text, const std::string& file_name,
                       std::vector<LoggedFrame>& out, std::string& error,
                       LogStats* stats = nullptr);

/// True for a "DROPCOUNT: dropped N CAN frame(s) ..." line; adds N to dropped.
bool is_candump_dropcount(std::string_view line, std::uint64_t& dropped);

/// Writes one line per frame.
void write_candump_log(std::ostream& out, const std::vector<LoggedFrame>& frames);

}  // namespace sftc::sil
