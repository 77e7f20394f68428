#pragma once
// Log writers behind one interface, for `sftc-replay convert`: candump -L (canlog/candump_log.hpp),
// Vector ASC as python-can's ASCWriter writes it (canlog/asc_log.hpp), BLF (canlog/blf_log.hpp).
// Frames go out one at a time; nothing is held but the current BLF container.
#include <memory>
#include <string>

#include "canlog/can_log.hpp"
#include "canlog/candump_log.hpp"

namespace sftc::sil {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// false and error() on a write error.
  virtual bool write(const LoggedFrame& frame) = 0;
  /// Completes the file (BLF: last container and header) and closes it.
  virtual bool finish() = 0;
  const std::string& error() const { return error_; }
  /// The source's start as its header wrote it (LogStats::start_date, e.g. ASC's "Mon Jan 01
  /// 12:00:00.000 PM 2024"); the ASC writer puts it in its date and Begin Triggerblock lines
  /// instead of the first frame's time. Call before the first write().
  virtual void set_start_date(const std::string& /*date*/) {}

 protected:
  std::string error_;
};

/// Writes `path` ("-" = standard output) in `format` (TRC is read-only: nullptr and an error).
std::unique_ptr<FrameSink> open_frame_sink(const std::string& path, LogFormat format,
                                           std::string& error);
/// The format a file name asks for: .blf, .asc (also .asc.gz is refused: writers do not compress),
/// else candump.
LogFormat format_for_path(const std::string& path);

/// One ASC frame line as python-can's ASCWriter writes it, without the newline, e.g.
/// "   1.000250 1  123             Rx   d 2 AA BB"; channel from channel_number(iface).
std::string format_asc_line(const LoggedFrame& frame);

}  // namespace sftc::sil
