#include "canlog/candump_log.hpp"

#include <cstdio>
#include <istream>
#include <ostream>

#include "log_text.hpp"

namespace sftc::sil {
namespace {

using detail::hex_value;

constexpr unsigned kFlagBrs = 0x1U;
constexpr unsigned kFlagEsi = 0x2U;
constexpr unsigned kFlagFdf = 0x4U;  // CANFD_FDF: set by newer kernels on every FD frame
constexpr char kHex[] = "0123456789ABCDEF";

std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

/// The FRAME token: id, kind, payload.
std::string parse_frame(std::string_view text, hal::CanFrame& f, std::uint8_t& raw_dlc) {
  const std::size_t hash = text.find('#');
  if (hash == std::string_view::npos) return "frame " + quoted(text) + " has no '#'";
  if (text.compare(hash, 3, "###") == 0) {
    return "CAN XL frame " + quoted(text) + " is not supported (classic CAN and CAN FD only)";
  }
  // "_D" after 8 bytes: the raw DLC 9..F of a classic frame (can-utils' len8_dlc form).
  const auto parse_raw_dlc = [&](std::string_view rest, std::size_t len) -> std::string {
    const int d = rest.size() == 2 ? hex_value(rest[1]) : -1;
    if (d < 9) return "raw DLC " + quoted(rest) + " must be one hex digit 9..F";
    if (len != hal::kMaxClassicLen || f.fd) {
      return "raw DLC " + quoted(rest) + " needs 8 data bytes, the frame has " +
             std::to_string(len);
    }
    raw_dlc = static_cast<std::uint8_t>(d);
    return {};
  };
  const std::string_view id_text = text.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8) {
    return "id " + quoted(id_text) + " must be 3 (standard) or 8 (extended) hex digits";
  }
  std::uint64_t id = 0;
  if (!detail::parse_unsigned(id_text, 16, 8, id))
    return "id " + quoted(id_text) + " is not hexadecimal";
  f = hal::CanFrame{};
  f.extended = id_text.size() == 8;
  if (!f.extended && id > hal::kMaxStandardId)
    return "standard id " + quoted(id_text) + " exceeds 7FF";
  if (f.extended) {
    if ((id & kCanErrFlag) != 0U) {
      f.error = true;
      id &= ~static_cast<std::uint64_t>(kCanErrFlag);
    }
    if (id > hal::kMaxExtendedId) {
      return (f.error ? "error frame id " : "extended id ") + quoted(id_text) +
             " sets bits above the 29-bit identifier";
    }
  }
  f.id = static_cast<std::uint32_t>(id);
  std::size_t pos = hash + 1;
  if (pos < text.size() && text[pos] == '#') {
    if (f.error) return "error frames are classic CAN: '##' (CAN FD) is not allowed";
    f.fd = true;
    if (pos + 1 >= text.size()) return "CAN FD frame lacks its flags nibble after '##'";
    const int flags = hex_value(text[pos + 1]);
    if (flags < 0) return "CAN FD flags " + quoted(text.substr(pos + 1, 1)) + " is not a hex digit";
    if ((static_cast<unsigned>(flags) & ~(kFlagBrs | kFlagEsi | kFlagFdf)) != 0U) {
      return "CAN FD flags " + quoted(text.substr(pos + 1, 1)) +
             " set an undefined bit (known: 1 BRS, 2 ESI, 4 FDF)";
    }
    f.brs = (static_cast<unsigned>(flags) & kFlagBrs) != 0U;
    f.esi = (static_cast<unsigned>(flags) & kFlagEsi) != 0U;
    pos += 2;
  } else if (pos < text.size() && (text[pos] == 'R' || text[pos] == 'r')) {
    if (f.error) return "an error frame cannot be a remote frame";
    f.rtr = true;
    std::string_view rest = text.substr(pos + 1);
    if (rest.empty()) return {};
    const std::size_t underscore = rest.find('_');
    const std::string_view length = rest.substr(0, underscore);
    if (length.size() != 1 || length[0] < '0' || length[0] > '8') {
      return "remote frame length " + quoted(length) + " must be one digit 0..8";
    }
    f.len = static_cast<std::uint8_t>(length[0] - '0');
    return underscore == std::string_view::npos ? std::string()
                                                : parse_raw_dlc(rest.substr(underscore), f.len);
  }
  const std::string_view data = text.substr(pos);
  std::size_t len = 0;
  std::size_t i = 0;
  // Fast path: plain hex pairs (what candump writes); anything else falls to the loop below.
  for (; i + 1 < data.size() && len < hal::kMaxFdLen; i += 2) {
    const int hi = hex_value(data[i]);
    const int lo = hex_value(data[i + 1]);
    if ((hi | lo) < 0) break;
    f.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  while (i < data.size()) {
    if (data[i] == '.') {  // can-utils accepts '.' between bytes
      ++i;
      continue;
    }
    if (data[i] == '_') {
      if (std::string what = parse_raw_dlc(data.substr(i), len); !what.empty()) return what;
      break;
    }
    if (i + 1 >= data.size() || data[i + 1] == '.' || data[i + 1] == '_') {
      return "data " + quoted(data) + " has an odd number of hex digits";
    }
    const int hi = hex_value(data[i]);
    const int lo = hex_value(data[i + 1]);
    if (hi < 0 || lo < 0) return "data " + quoted(data) + " is not hex";
    if (len >= hal::kMaxFdLen) return "data " + quoted(data) + " is longer than 64 bytes";
    f.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  if (!hal::frame_len_is_valid(static_cast<std::uint8_t>(len), f.fd)) {
    return "payload of " + std::to_string(len) + " bytes is not a valid " +
           (f.fd ? "CAN FD" : "classic CAN") + " length";
  }
  f.len = static_cast<std::uint8_t>(len);
  return {};
}

}  // namespace

std::string format_candump_frame(const hal::CanFrame& frame) {
  std::string s;
  s.reserve(16 + 2U * frame.len);
  char id[16];
  if (frame.error) {
    std::snprintf(id, sizeof id, "%08X", static_cast<unsigned>(frame.id | kCanErrFlag));
  } else {
    std::snprintf(id, sizeof id, frame.extended ? "%08X" : "%03X", static_cast<unsigned>(frame.id));
  }
  s += id;
  if (frame.rtr && !frame.fd) {
    s += "#R";
    if (frame.len > 0 && frame.len <= hal::kMaxClassicLen) s += static_cast<char>('0' + frame.len);
    return s;
  }
  if (frame.fd) {
    s += "##";
    s += kHex[(frame.brs ? kFlagBrs : 0U) | (frame.esi ? kFlagEsi : 0U)];
  } else {
    s += '#';
  }
  const std::uint8_t len = frame.len > hal::kMaxFdLen ? hal::kMaxFdLen : frame.len;
  for (std::uint8_t i = 0; i < len; ++i) {
    s += kHex[frame.data[i] >> 4U];
    s += kHex[frame.data[i] & 0x0FU];
  }
  return s;
}

std::string format_candump_line(std::uint64_t time_us, const std::string& iface,
                                const hal::CanFrame& frame) {
  LoggedFrame f;
  f.time_ns = time_us * 1000U;
  f.iface = iface;
  f.frame = frame;
  return format_candump_line(f);
}

std::string format_candump_line(const LoggedFrame& f) {
  char head[40];
  const unsigned long long sec = f.time_ns / 1000000000ULL;
  const unsigned long long ns = f.time_ns % 1000000000ULL;
  // Nine digits when the log had them, and whenever six would lose a nanosecond (e.g. an ASC
  // log's relative times summed): the writer never drops time.
  if (f.time_digits == 9 || ns % 1000U != 0U) {
    std::snprintf(head, sizeof head, "(%010llu.%09llu) ", sec, ns);
  } else {
    std::snprintf(head, sizeof head, "(%010llu.%06llu) ", sec, ns / 1000U);
  }
  std::string line = head;
  line += f.iface;
  line += ' ';
  line += format_candump_frame(f.frame);
  if (f.raw_dlc > hal::kMaxClassicLen && !f.frame.fd && f.frame.len == hal::kMaxClassicLen) {
    line += '_';
    line += kHex[f.raw_dlc & 0x0FU];
  }
  if (f.direction == Direction::kRx) line += " R";
  if (f.direction == Direction::kTx) line += " T";
  return line;
}

bool is_candump_comment_or_blank(std::string_view line) {
  const std::string_view t = detail::trim(line);
  return t.empty() || t.front() == '#';
}

std::string parse_candump_line(std::string_view line, LoggedFrame& out) {
  const std::string_view t = detail::trim(line);
  if (t.empty() || t.front() != '(') return "expected '(SEC.FRAC) IFACE ID#DATA', got " + quoted(t);
  const std::size_t close = t.find(')');
  if (close == std::string_view::npos) return "timestamp has no closing ')'";
  // Field by field rather than out = LoggedFrame{}: keeps iface's buffer (parse_frame resets
  // frame).
  out.direction = Direction::kNone;
  out.raw_dlc = 0;
  if (std::string what =
          detail::parse_decimal_time(t.substr(1, close - 1), 6, out.time_ns, out.time_digits);
      !what.empty()) {
    return what;
  }
  const std::string_view rest = t.substr(close + 1);
  if (rest.empty() || !detail::is_space(rest.front()))
    return "expected a blank after the timestamp";
  thread_local std::vector<std::string_view> tokens;  // reused: no allocation per line
  detail::split_tokens(rest, tokens);
  if (tokens.size() < 2) return "expected 'IFACE ID#DATA' after the timestamp";
  out.iface.assign(tokens[0].data(), tokens[0].size());
  if (std::string what = parse_frame(tokens[1], out.frame, out.raw_dlc); !what.empty()) return what;
  if (tokens.size() >= 3) {
    if (tokens.size() > 3 || (tokens[2] != "R" && tokens[2] != "T")) {
      return "unexpected " + quoted(tokens[2]) +
             " after the frame (only the direction R or T may follow)";
    }
    out.direction = tokens[2] == "R" ? Direction::kRx : Direction::kTx;
  }
  out.frame.timestamp_us = out.time_us();
  return {};
}

bool read_candump_text(std::string_view text, const std::string& file_name,
                       std::vector<LoggedFrame>& out, std::string& error, LogStats* stats) {
  out.reserve(out.size() + detail::count_lines(text));
  std::size_t number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::string_view line = detail::next_line(text, pos);
    ++number;
    if (is_candump_comment_or_blank(line)) continue;
    if (std::uint64_t dropped = 0; is_candump_dropcount(line, dropped)) {
      if (stats != nullptr) {
        ++stats->dropcount_lines;
        stats->dropped_frames += dropped;
      }
      continue;
    }
    LoggedFrame& f = out.emplace_back();
    const std::string what = parse_candump_line(line, f);
    if (!what.empty()) {
      out.pop_back();
      error = file_name + ":" + std::to_string(number) + ": " + what;
      return false;
    }
  }
  return true;
}

bool read_candump_log(std::istream& in, const std::string& file_name, std::vector<LoggedFrame>& out,
                      std::string& error) {
  std::string text;
  if (!detail::slurp(in, text)) {
    error = file_name + ": read error";
    return false;
  }
  return read_candump_text(text, file_name, out, error);
}

bool is_candump_dropcount(std::string_view line, std::uint64_t& dropped) {
  // candump -d: "DROPCOUNT: dropped %u CAN frame%s on '%s' socket (total drops %u)"
  constexpr std::string_view kTag = "DROPCOUNT:";
  constexpr std::string_view kDropped = "dropped ";
  std::string_view t = detail::trim(line);
  if (t.substr(0, kTag.size()) != kTag) return false;
  t = detail::trim(t.substr(kTag.size()));
  if (t.substr(0, kDropped.size()) == kDropped) {
    t.remove_prefix(kDropped.size());
    std::uint64_t n = 0;
    const std::size_t end = std::min(t.find(' '), t.size());
    if (detail::parse_unsigned(t.substr(0, end), 10, 10, n)) dropped += n;
  }
  return true;
}

void write_candump_log(std::ostream& out, const std::vector<LoggedFrame>& frames) {
  for (const auto& f : frames) out << format_candump_line(f) << '\n';
}

}  // namespace sftc::sil
