#pragma once
// Streaming log readers: a FrameSource yields a log's frames one at a time, so memory stays flat
// whatever the log's length. The format is taken from the content (canlog/can_log.hpp: candump -L,
// Vector ASC; "LOGG" = Vector BLF, sil/blf_log.hpp; a ';' first line = PEAK TRC, sil/trc_log.hpp),
// and gzip is undone on the fly for every format (a .log.gz reads as the .log). Errors are values:
// next() returns false and error() says "FILE:LINE: what" (text) or "FILE: byte N: what" (BLF).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "canlog/can_log.hpp"
#include "canlog/candump_log.hpp"

namespace sftc::sil {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame into out: true; false at the end of the log or on an error (error() non-empty).
  virtual bool next(LoggedFrame& out) = 0;
  /// Bytes of the (decompressed) log consumed so far, for progress.
  virtual std::uint64_t offset() const = 0;
  const std::string& error() const { return error_; }
  const LogStats& stats() const { return stats_; }
  LogFormat format() const { return format_; }
  const std::string& name() const { return name_; }

 protected:
  FrameSource(std::string name, LogFormat format) : name_(std::move(name)), format_(format) {}
  std::string name_;
  LogFormat format_;
  std::string error_;
  LogStats stats_;
};

/// Opens `path` ("-" = standard input). nullptr and "FILE: what" in error when it cannot be
/// opened or its first bytes cannot be read.
std::unique_ptr<FrameSource> open_frame_source(const std::string& path, std::string& error);
/// The same over bytes in memory (tests, fuzzing); `data` must outlive the source.
std::unique_ptr<FrameSource> memory_frame_source(std::string_view data, const std::string& name,
                                                 std::string& error);
/// The format of a log whose (decompressed) data starts with `head`.
LogFormat detect_format(std::string_view head);
/// "candump", "asc", "blf", "trc".
const char* format_name(LogFormat format);

}  // namespace sftc::sil
