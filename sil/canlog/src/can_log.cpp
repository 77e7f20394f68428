#include "canlog/can_log.hpp"

#include <cctype>
#include <fstream>
#include <iostream>

#include "canlog/asc_log.hpp"
#include "canlog/frame_source.hpp"
#include "log_text.hpp"

namespace sftc::sil {
namespace {

bool starts_with_word(std::string_view s, std::string_view word) {
  if (s.size() < word.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[i])) != word[i]) return false;
  }
  return s.size() == word.size() || detail::is_space(s[word.size()]);
}

}  // namespace

LogFormat detect_log_format(std::string_view text) {
  std::string_view first;
  for (std::size_t pos = 0; pos < text.size() && first.empty();) {
    first = detail::trim(detail::next_line(text, pos));
  }
  if (first.empty() || first[0] == '(' || first[0] == '#') return LogFormat::kCandump;
  if (starts_with_word(first, "date") || starts_with_word(first, "base") ||
      first.substr(0, 2) == "//" || starts_with_word(first, "begin") ||
      starts_with_word(first, "internal") ||
      std::isdigit(static_cast<unsigned char>(first[0])) != 0) {
    return LogFormat::kAsc;
  }
  return LogFormat::kCandump;  // whose reader names the bad line
}

namespace {

bool read_all(std::unique_ptr<FrameSource> source, std::vector<LoggedFrame>& out,
              std::string& error, LogFormat* format) {
  if (!source) return false;
  if (format != nullptr) *format = source->format();
  LoggedFrame f;
  while (source->next(f)) out.push_back(f);
  error = source->error();
  return error.empty();
}

}  // namespace

bool read_can_text(std::string_view text, const std::string& name, std::vector<LoggedFrame>& out,
                   std::string& error, LogFormat* format) {
  return read_all(memory_frame_source(text, name, error), out, error, format);
}

bool read_can_log(std::istream& in, const std::string& name, std::vector<LoggedFrame>& out,
                  std::string& error, LogFormat* format) {
  std::string text;
  if (!detail::slurp(in, text)) {
    error = name + ": read error";
    return false;
  }
  return read_can_text(text, name, out, error, format);
}

bool read_can_log(const std::string& path, std::vector<LoggedFrame>& out, std::string& error,
                  LogFormat* format) {
  return read_all(open_frame_source(path, error), out, error, format);
}

}  // namespace sftc::sil
