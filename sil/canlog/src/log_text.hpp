#pragma once
// Small text helpers the log readers share (private to sil/src).
#include <algorithm>
#include <cstdint>
#include <istream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace sftc::sil::detail {

/// Hex digit values, -1 for any other byte (one load instead of three range tests per digit).
struct HexTable {
  std::int8_t v[256];
  constexpr HexTable() : v() {
    for (int i = 0; i < 256; ++i) v[i] = -1;
    for (int i = 0; i < 10; ++i) v['0' + i] = static_cast<std::int8_t>(i);
    for (int i = 0; i < 6; ++i) {
      v['A' + i] = static_cast<std::int8_t>(10 + i);
      v['a' + i] = static_cast<std::int8_t>(10 + i);
    }
  }
};
inline constexpr HexTable kHexTable{};

inline int hex_value(char c) {
  return kHexTable.v[static_cast<unsigned char>(c)];
}

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/// Digits of `base` (10 or 16) only, at most `max_digits` of them, into value.
inline bool parse_unsigned(std::string_view s, int base, std::size_t max_digits,
                           std::uint64_t& value) {
  if (s.empty() || s.size() > max_digits) return false;
  value = 0;
  for (char c : s) {
    const int v = hex_value(c);
    if (v < 0 || v >= base) return false;
    value = value * static_cast<std::uint64_t>(base) + static_cast<std::uint64_t>(v);
  }
  return true;
}

/// Whitespace-separated tokens into `tokens` (cleared first; its capacity is reused, so a reader
/// that keeps one vector allocates nothing per line).
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Whitespace-separated tokens.
inline std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// "SEC.FRAC" with 1..9 fractional digits (exactly `digits` if non-zero) to ns; the fraction
/// digit count in frac_digits. Returns an empty string or what is wrong.
inline std::string parse_decimal_time(std::string_view s, std::size_t digits, std::uint64_t& ns,
                                      std::uint8_t& frac_digits) {
  const std::size_t dot = s.find('.');
  if (dot == std::string_view::npos) return "timestamp '" + std::string(s) + "' has no '.'";
  std::uint64_t sec = 0, frac = 0;
  // 18446744072 s is the largest whole second that still fits in uint64 ns.
  if (!parse_unsigned(s.substr(0, dot), 10, 11, sec) || sec > 18446744072ULL) {
    return "timestamp seconds '" + std::string(s.substr(0, dot)) +
           "' are not a number of at most 11 digits";
  }
  const std::string_view f = s.substr(dot + 1);
  if (digits != 0 ? (f.size() != 6 && f.size() != 9) : (f.empty() || f.size() > 9)) {
    return "timestamp '" + std::string(s) + "' needs " + (digits != 0 ? "6 or 9" : "1 to 9") +
           " fractional digits, has " + std::to_string(f.size());
  }
  if (!parse_unsigned(f, 10, 9, frac))
    return "timestamp fraction '" + std::string(f) + "' is not decimal";
  for (std::size_t i = f.size(); i < 9; ++i) frac *= 10U;
  ns = sec * 1000000000ULL + frac;
  frac_digits = static_cast<std::uint8_t>(f.size());
  return {};
}

inline std::size_t count_lines(std::string_view text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1U;
}

/// The line starting at pos (without its '\n'); pos moves past it.
inline std::string_view next_line(std::string_view text, std::size_t& pos) {
  const std::size_t end = std::min(text.find('\n', pos), text.size());
  const std::string_view line = text.substr(pos, end - pos);
  pos = end + 1;
  return line;
}

inline bool slurp(std::istream& in, std::string& text) {
  std::ostringstream all;
  all << in.rdbuf();
  text = std::move(all).str();
  return !in.bad();
}

}  // namespace sftc::sil::detail
