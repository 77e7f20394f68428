#pragma once
// candump -L log lines: "(sec.usec) iface frame", frame = "ID#DATA" (classic, 3 or 8 hex digit id),
// "ID##FDATA" (CAN FD, F = flags nibble: 1 BRS, 2 ESI), readable by can-utils' canplayer and
// python-can's CanutilsLogReader. Error frames are not produced by the SIL and are rejected on
// read.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "hal/can_frame.hpp"

namespace sftc::sil {

struct LoggedFrame {
  std::uint64_t time_us = 0;  ///< log timestamp [us]
  std::string iface;
  hal::CanFrame frame{};
};

/// One log line without the newline, e.g. "(0000000001.000250) vcan0 123#0011AABB".
std::string format_candump_line(std::uint64_t time_us, const std::string& iface,
                                const hal::CanFrame& frame);

/// Parse one line; returns an empty string on success, else what is wrong with it.
std::string parse_candump_line(const std::string& line, LoggedFrame& out);

/// Read a whole log. Lines not starting with '(' are skipped as canplayer does (comments); any
/// other malformed line is an error "FILE:LINE: what" in `error` and reading stops.
bool read_candump_log(std::istream& in, const std::string& file_name, std::vector<LoggedFrame>& out,
                      std::string& error);

}  // namespace sftc::sil
