#include "canlog/frame_source.hpp"

#include <fcntl.h>

#include <cerrno>
#include <cstring>

#include "canlog/asc_log.hpp"
#include "frame_sources.hpp"
#include "log_text.hpp"

namespace sftc::sil {
namespace detail {
namespace {

/// The text readers' common loop: one line at a time, its number for the messages.
class LineSource : public FrameSource {
 protected:
  LineSource(std::unique_ptr<BufferedInput> in, std::string name, LogFormat format)
      : FrameSource(std::move(name), format), in_(std::move(in)) {}
  std::uint64_t offset() const override { return in_->offset(); }
  bool fail(const std::string& what) {
    error_ = name_ + ":" + std::to_string(line_) + ": " + what;
    return false;
  }
  bool end() {
    if (in_->line_too_long()) return fail_at(line_ + 1, in_->error());
    if (!in_->error().empty()) error_ = name_ + ": " + in_->error();
    return false;
  }
  bool fail_at(std::size_t line, const std::string& what) {
    error_ = name_ + ":" + std::to_string(line) + ": " + what;
    return false;
  }
  std::unique_ptr<BufferedInput> in_;
  std::size_t line_ = 0;
};

class CandumpSource final : public LineSource {
 public:
  CandumpSource(std::unique_ptr<BufferedInput> in, std::string name)
      : LineSource(std::move(in), std::move(name), LogFormat::kCandump) {}
  bool next(LoggedFrame& out) override {
    std::string_view line;
    while (in_->next_line(line)) {
      ++line_;
      if (line.empty() || line[0] != '(') {  // the rare lines first checked for what they are
        if (is_candump_comment_or_blank(line)) continue;
        if (is_candump_dropcount(line, stats_.dropped_frames)) {
          ++stats_.dropcount_lines;
          continue;
        }
      }
      const std::string what = parse_candump_line(line, out);
      if (!what.empty()) return fail(what);
      return true;
    }
    return end();
  }
};

class AscSource final : public LineSource {
 public:
  AscSource(std::unique_ptr<BufferedInput> in, std::string name)
      : LineSource(std::move(in), std::move(name), LogFormat::kAsc) {}
  bool next(LoggedFrame& out) override {
    std::string_view line;
    while (in_->next_line(line)) {
      ++line_;
      bool is_frame = false;
      const std::string what = parse_asc_line(line, state_, out, is_frame);
      if (!what.empty()) return fail(what);
      if (is_frame) return true;
      stats_.skipped_events = state_.skipped_events;  // only on the rare lines without a frame
      if (state_.date != stats_.start_date) stats_.start_date = state_.date;
    }
    return end();
  }

 private:
  AscState state_;
};

}  // namespace

std::unique_ptr<FrameSource> make_candump_source(std::unique_ptr<BufferedInput> in,
                                                 std::string name) {
  return std::make_unique<CandumpSource>(std::move(in), std::move(name));
}
std::unique_ptr<FrameSource> make_asc_source(std::unique_ptr<BufferedInput> in, std::string name) {
  return std::make_unique<AscSource>(std::move(in), std::move(name));
}

}  // namespace detail

namespace {

std::unique_ptr<FrameSource> open_from(std::unique_ptr<detail::RawInput> raw,
                                       const std::string& name, std::string& error) {
  auto in = std::make_unique<detail::BufferedInput>(detail::open_maybe_gzip(std::move(raw)));
  const std::string_view head = in->peek(4096);
  if (!in->error().empty()) {
    error = name + ": " + in->error();
    return nullptr;
  }
  switch (detect_format(head)) {
    case LogFormat::kBlf:
      return detail::make_blf_source(std::move(in), name);
    case LogFormat::kTrc:
      return detail::make_trc_source(std::move(in), name);
    case LogFormat::kAsc:
      return detail::make_asc_source(std::move(in), name);
    case LogFormat::kCandump:
      break;
  }
  return detail::make_candump_source(std::move(in), name);
}

}  // namespace

LogFormat detect_format(std::string_view head) {
  if (head.substr(0, 4) == "LOGG") return LogFormat::kBlf;
  for (std::size_t pos = 0; pos < head.size();) {
    const std::string_view line = detail::trim(detail::next_line(head, pos));
    if (line.empty()) continue;
    if (line[0] == ';') return LogFormat::kTrc;
    break;
  }
  return detect_log_format(head);
}

const char* format_name(LogFormat format) {
  switch (format) {
    case LogFormat::kAsc:
      return "asc";
    case LogFormat::kBlf:
      return "blf";
    case LogFormat::kTrc:
      return "trc";
    case LogFormat::kCandump:
      break;
  }
  return "candump";
}

std::unique_ptr<FrameSource> open_frame_source(const std::string& path, std::string& error) {
  if (path == "-") return open_from(detail::open_fd_input(0, false), "<stdin>", error);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = path + ": cannot open";
    return nullptr;
  }
  return open_from(detail::open_fd_input(fd, true), path, error);
}

std::unique_ptr<FrameSource> memory_frame_source(std::string_view data, const std::string& name,
                                                 std::string& error) {
  return open_from(detail::open_memory_input(data), name, error);
}

}  // namespace sftc::sil
