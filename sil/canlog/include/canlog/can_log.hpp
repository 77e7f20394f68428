#pragma once
// A CAN log file read whole into memory: candump -L (canlog/candump_log.hpp), Vector ASC
// (canlog/asc_log.hpp), BLF or TRC, gzip-compressed or not (through sil/frame_source.hpp, which
// streams them; prefer it for long logs). The format is taken from the content: a file whose first
// line that is not blank is "(..." or a '#' comment is candump, one starting with an ASC header
// keyword (date, base, //, Begin Triggerblock, internal events logged) or a timestamp is ASC.
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "canlog/candump_log.hpp"

namespace sftc::sil {

enum class LogFormat : std::uint8_t { kCandump, kAsc, kBlf, kTrc };

/// Reads `path` ("-" = standard input). false and "FILE[:LINE]: what" in error on failure.
bool read_can_log(const std::string& path, std::vector<LoggedFrame>& out, std::string& error,
                  LogFormat* format = nullptr);
/// The same from a stream or from text; `name` appears in the messages.
bool read_can_log(std::istream& in, const std::string& name, std::vector<LoggedFrame>& out,
                  std::string& error, LogFormat* format = nullptr);
bool read_can_text(std::string_view text, const std::string& name, std::vector<LoggedFrame>& out,
                   std::string& error, LogFormat* format = nullptr);
/// The format read_can_text would pick.
LogFormat detect_log_format(std::string_view text);

}  // namespace sftc::sil
