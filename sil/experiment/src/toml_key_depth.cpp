#include "experiment/toml_key_depth.hpp"

#include <vector>

namespace sftc::sil {

namespace {

/// Where the scanner is: reading a key (line start, a header, an inline table's entry) or a value.
enum class Context { kKey, kValue };
/// What an open bracket is: a [table] header, an array value or an inline table.
enum class Open { kHeader, kArray, kInline };

struct Scanner {
  Scanner(std::string_view t, std::size_t max) : text(t), max_parts(max) {}
  std::string_view text;
  std::size_t max_parts;
  std::size_t i = 0, line = 1, line_start = 0;
  std::vector<Open> open;
  Context context = Context::kKey;
  std::size_t parts = 0, key_line = 0, key_column = 0;

  void start_key() {
    context = Context::kKey;
    parts = 0;
  }
  /// Skips a string starting at i (basic, literal, either multi-line), counting its newlines.
  void skip_string() {
    const char q = text[i];
    const bool multi = text.substr(i, 3) == std::string_view(q == '"' ? "\"\"\"" : "'''");
    i += multi ? 3 : 1;
    while (i < text.size()) {
      const char c = text[i];
      if (c == '\\' && q == '"') {
        i += 2;
        continue;
      }
      if (c == '\n') {
        if (!multi) return;  // an unterminated string: the parser says so
        ++line;
        line_start = i + 1;
      }
      if (c == q &&
          (!multi || text.substr(i, 3) == std::string_view(q == '"' ? "\"\"\"" : "'''"))) {
        i += multi ? 3 : 1;
        return;
      }
      ++i;
    }
  }
  /// A key part (bare or quoted) begins at i: count it.
  bool count_part() {
    if (parts == 0) {
      key_line = line;
      key_column = i - line_start + 1;
    }
    return ++parts > max_parts;
  }
};

}  // namespace

TomlKeyDepth find_deep_toml_key(std::string_view text, std::size_t max_parts) {
  Scanner s(text, max_parts);
  bool in_part = false;  // inside a bare key part
  while (s.i < text.size()) {
    const char c = text[s.i];
    const bool in_key = s.context == Context::kKey;
    if (c == '#') {
      while (s.i < text.size() && text[s.i] != '\n') ++s.i;
      continue;
    }
    if (c == '\n') {
      ++s.line;
      s.line_start = s.i + 1;
      ++s.i;
      in_part = false;
      if (s.open.empty() || s.open.back() == Open::kHeader) {
        s.open.clear();
        s.start_key();
      }
      continue;
    }
    if (c == '"' || c == '\'') {
      if (in_key && s.count_part()) break;
      s.skip_string();
      in_part = false;
      continue;
    }
    if (in_key) {
      const bool bare = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '-';
      if (bare && !in_part) {
        in_part = true;
        if (s.count_part()) break;
      } else if (!bare) {
        in_part = false;
      }
      if (c == '=') {
        s.context = Context::kValue;
      } else if (c == '[' && s.parts == 0 && s.open.empty()) {
        s.open.push_back(Open::kHeader);  // [table] or [[array of tables]]
      } else if (c == ']' && !s.open.empty() && s.open.back() == Open::kHeader) {
        s.open.pop_back();
      } else if (c == '}' && !s.open.empty() && s.open.back() == Open::kInline) {
        s.open.pop_back();  // {} or a trailing comma
        s.context = Context::kValue;
      }
      ++s.i;
      continue;
    }
    // A value: only brackets and commas change what comes next.
    if (c == '[') {
      s.open.push_back(Open::kArray);
    } else if (c == '{') {
      s.open.push_back(Open::kInline);
      s.start_key();
    } else if ((c == ']' || c == '}') && !s.open.empty()) {
      s.open.pop_back();
    } else if (c == ',' && !s.open.empty() && s.open.back() == Open::kInline) {
      s.start_key();
    }
    ++s.i;
  }
  if (s.parts > max_parts) return {s.key_line, s.key_column, s.parts};
  return {};
}

}  // namespace sftc::sil
