#include "canlog/asc_log.hpp"

#include <cctype>
#include <istream>

#include "log_text.hpp"

namespace sftc::sil {
namespace {

using detail::split_tokens;
using Tokens = std::vector<std::string_view>;

std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

/// "100" or "1ABx" (extended) in the file's base.
std::string parse_id(std::string_view s, int base, hal::CanFrame& f) {
  const bool extended = !s.empty() && (s.back() == 'x' || s.back() == 'X');
  const std::string_view digits = extended ? s.substr(0, s.size() - 1) : s;
  std::uint64_t id = 0;
  if (!detail::parse_unsigned(digits, base, base == 16 ? 8 : 10, id)) {
    return "id " + quoted(s) + " is not a " + (base == 16 ? "hex" : "decimal") +
           " number (with 'x' if extended)";
  }
  if (id > (extended ? hal::kMaxExtendedId : hal::kMaxStandardId)) {
    return (extended ? "extended id " : "standard id ") + quoted(s) + " is out of range";
  }
  f.id = static_cast<std::uint32_t>(id);
  f.extended = extended;
  return {};
}

std::string parse_direction(std::string_view s, LoggedFrame& out) {
  if (s == "Rx") {
    out.direction = Direction::kRx;
  } else if (s == "Tx") {
    out.direction = Direction::kTx;
  } else {
    return "direction must be Rx or Tx, got " + quoted(s);
  }
  return {};
}

std::string parse_bytes(const Tokens& t, std::size_t first, std::size_t count, int base,
                        hal::CanFrame& f) {
  if (t.size() < first + count) {
    return "expected " + std::to_string(count) + " data bytes, found " +
           std::to_string(t.size() - first);
  }
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t b = 0;
    if (!detail::parse_unsigned(t[first + i], base, base == 16 ? 2 : 3, b) || b > 0xFFU) {
      return "data byte " + quoted(t[first + i]) + " is not a " + (base == 16 ? "hex" : "decimal") +
             " byte";
    }
    f.data[i] = static_cast<std::uint8_t>(b);
  }
  f.len = static_cast<std::uint8_t>(count);
  return {};
}

/// CANoe's trailer after a classic frame's bytes: "Length = NS BitCount = N ID = DEC[x]" (message
/// duration [ns], bits on the wire, the id in decimal), in any order, any subset. The ID must be
/// the frame's own. Returns an empty string or what is wrong; `first` is the first trailer token.
std::string parse_canoe_trailer(const Tokens& t, std::size_t first, const hal::CanFrame& f,
                                const std::string& after) {
  for (std::size_t k = first; k < t.size(); k += 3) {
    const std::string_view key = t[k];
    if ((key != "Length" && key != "BitCount" && key != "ID") || k + 1 >= t.size() ||
        t[k + 1] != "=") {
      return "unexpected " + quoted(key) + " after " + after;
    }
    if (k + 2 >= t.size()) return "trailer " + std::string(key) + " = lacks its value";
    std::string_view value = t[k + 2];
    const bool x = key == "ID" && !value.empty() && (value.back() == 'x' || value.back() == 'X');
    if (x) value.remove_suffix(1);
    std::uint64_t v = 0;
    if (!detail::parse_unsigned(value, 10, 20, v))
      return "trailer " + std::string(key) + " = " + quoted(t[k + 2]) + " is not a decimal number";
    if (key == "ID" && (v != f.id || x != f.extended)) {
      return "trailer ID = " + std::string(t[k + 2]) + " is not the frame's id (" +
             std::to_string(f.id) + (f.extended ? "x" : "") + ")";
    }
  }
  return {};
}

/// After the timestamp: CHANNEL ErrorFrame, or CHANNEL ID DIR d DLC BYTES / CHANNEL ID DIR r [DLC].
std::string parse_classic(const Tokens& t, int base, LoggedFrame& out) {
  hal::CanFrame& f = out.frame;
  if (t.size() >= 2 && t[1] == "ErrorFrame") {
    // CANoe may add its error details (ECC: ..., Flags = ... Code = ... Position = ...): not kept.
    f.error = true;
    f.extended = true;
    f.id = 0x80U;  // CAN_ERR_BUSERROR, as python-can writes an ASC error frame to candump
    return {};
  }
  if (t.size() < 4) return "expected 'CHANNEL ID Rx|Tx d|r DLC [BYTES]' after the timestamp";
  if (std::string what = parse_id(t[1], base, f); !what.empty()) return what;
  if (std::string what = parse_direction(t[2], out); !what.empty()) return what;
  if (t[3] != "d" && t[3] != "r")
    return "frame type must be d (data) or r (remote), got " + quoted(t[3]);
  const bool remote = t[3] == "r";
  if (t.size() < 5) {
    if (remote) {
      f.rtr = true;
      return {};
    }
    return "data frame lacks its DLC";
  }
  std::uint64_t dlc = 0;
  if (!detail::parse_unsigned(t[4], base, 2, dlc) || dlc > 15U)
    return "DLC " + quoted(t[4]) + " is not 0..15";
  if (dlc > hal::kMaxClassicLen) return "classic DLC " + quoted(t[4]) + " above 8 is not supported";
  if (remote) {
    f.rtr = true;
    f.len = static_cast<std::uint8_t>(dlc);
    return parse_canoe_trailer(t, 5, f, "the remote frame's DLC");
  }
  if (std::string what = parse_bytes(t, 5, dlc, base, f); !what.empty()) return what;
  return parse_canoe_trailer(t, 5 + dlc, f, std::to_string(dlc) + " data bytes");
}

/// After the timestamp: CANFD CHANNEL DIR ID [NAME] BRS ESI DLC LEN BYTES [8 trailer words].
std::string parse_fd(const Tokens& t, int base, LoggedFrame& out) {
  hal::CanFrame& f = out.frame;
  constexpr std::size_t kMaxTrailer = 8;
  if (t.size() < 4) return "expected 'CANFD CHANNEL Rx|Tx ID ...' after the timestamp";
  if (!all_digits(t[1])) return "CANFD channel " + quoted(t[1]) + " is not a number";
  out.iface.assign(t[1].data(), t[1].size());
  if (std::string what = parse_direction(t[2], out); !what.empty()) return what;
  if (t[3] == "ErrorFrame") {  // CANoe's details after it (error text, flags, ...) are not kept
    f.error = true;
    f.extended = true;
    f.id = 0x80U;
    return {};
  }
  if (std::string what = parse_id(t[3], base, f); !what.empty()) return what;
  std::size_t i = 4;
  if (i < t.size() && !all_digits(t[i])) ++i;  // symbolic name (python-can's rule: not all digits)
  if (t.size() < i + 4) return "expected 'BRS ESI DLC LENGTH' after the CANFD id";
  if (t[i] != "0" && t[i] != "1") return "BRS must be 0 or 1, got " + quoted(t[i]);
  if (t[i + 1] != "0" && t[i + 1] != "1") return "ESI must be 0 or 1, got " + quoted(t[i + 1]);
  f.fd = true;
  f.brs = t[i] == "1";
  f.esi = t[i + 1] == "1";
  std::uint64_t dlc = 0, length = 0;
  if (!detail::parse_unsigned(t[i + 2], base, 2, dlc) || dlc > 15U)
    return "DLC " + quoted(t[i + 2]) + " is not 0..15";
  if (!detail::parse_unsigned(t[i + 3], 10, 2, length))
    return "data length " + quoted(t[i + 3]) + " is not a number";
  const std::uint8_t dlc_len = hal::dlc_to_len(static_cast<std::uint8_t>(dlc));
  const auto mismatch = [&] {
    return "DLC " + std::string(t[i + 2]) + " means " + std::to_string(dlc_len) +
           " bytes, the data length says " + std::string(t[i + 3]);
  };
  // 0 bytes may be a remote frame and 8 bytes with DLC 9..F a classic raw DLC: the flags decide.
  const bool maybe_remote = length == 0,
             maybe_raw_dlc = length == hal::kMaxClassicLen && dlc > length;
  if (length != dlc_len && !maybe_remote && !maybe_raw_dlc) return mismatch();
  if (std::string what = parse_bytes(t, i + 4, length, base, f); !what.empty()) return what;
  const std::size_t first_trailer = i + 4 + length;
  const std::size_t trailer = t.size() - first_trailer;
  if (trailer > kMaxTrailer) {
    return std::to_string(trailer) + " words after the " + std::to_string(length) +
           " data bytes, at most 8 expected (duration, length, flags, CRC, bit timings)";
  }
  for (std::size_t k = first_trailer; k < t.size(); ++k) {
    std::uint64_t v = 0;
    if (!detail::parse_unsigned(t[k], 16, 16, v))
      return "trailer word " + quoted(t[k]) + " is not a number";
  }
  // The flags word (third after the data), when written, decides the frame kind: CANoe and
  // can-utils' log2asc -f write classic frames as CANFD lines without the FD bit.
  constexpr std::uint64_t kFlagRtr = 0x10U, kFlagFdf = 0x1000U, kFlagBrs = 0x2000U,
                          kFlagEsi = 0x4000U;
  if (trailer >= 3) {
    std::uint64_t flags = 0;
    detail::parse_unsigned(t[first_trailer + 2], 16, 16, flags);
    f.fd = (flags & kFlagFdf) != 0U;
    f.brs = f.fd && (flags & kFlagBrs) != 0U;
    f.esi = f.fd && (flags & kFlagEsi) != 0U;
    f.rtr = !f.fd && (flags & kFlagRtr) != 0U;
  }
  if (f.rtr && length == 0) {
    if (dlc > hal::kMaxClassicLen) return "remote frame DLC " + quoted(t[i + 2]) + " is above 8";
    f.len = static_cast<std::uint8_t>(dlc);
    return {};
  }
  if (length != dlc_len && !(maybe_raw_dlc && !f.fd)) return mismatch();
  if (!f.fd && length > hal::kMaxClassicLen) {
    return "classic frame (no FD bit 0x1000 in the flags word) of " + std::to_string(length) +
           " bytes";
  }
  if (!f.fd && dlc > hal::kMaxClassicLen) out.raw_dlc = static_cast<std::uint8_t>(dlc);
  return {};
}

}  // namespace

std::string parse_asc_line(std::string_view line, AscState& state, LoggedFrame& out,
                           bool& is_frame) {
  is_frame = false;
  const std::string_view s = detail::trim(line);
  if (s.empty() || s.substr(0, 2) == "//") return {};
  thread_local Tokens t;  // reused: no allocation per line
  split_tokens(s, t);
  if (iequals(t[0], "date")) {  // the measurement's start, kept as written (LogStats::start_date)
    state.date.assign(detail::trim(s.substr(t[0].size())));
    return {};
  }
  if (iequals(t[0], "base")) {
    if (t.size() < 2 || (t[1] != "hex" && t[1] != "dec")) {
      return "base must be hex or dec, got " + quoted(t.size() < 2 ? "" : t[1]);
    }
    if (t.size() > 2 &&
        !(t.size() == 4 && t[2] == "timestamps" && (t[3] == "absolute" || t[3] == "relative"))) {
      return "expected 'base hex|dec [timestamps absolute|relative]'";
    }
    state.base = t[1] == "dec" ? 10 : 16;
    state.relative = t.size() == 4 && t[3] == "relative";
    return {};
  }
  if (t.size() == 3 && iequals(t[0], "internal") && iequals(t[1], "events") &&
      iequals(t[2], "logged"))
    return {};
  if (t.size() == 4 && iequals(t[0], "no") && iequals(t[1], "internal") &&
      iequals(t[2], "events") && iequals(t[3], "logged")) {
    return {};
  }
  if (iequals(t[0], "begin") && t.size() >= 2 && iequals(t[1], "triggerblock")) return {};
  if (t.size() == 2 && iequals(t[0], "end") && iequals(t[1], "triggerblock")) return {};

  out = LoggedFrame{};
  std::uint8_t digits = 0;
  if (std::string what = detail::parse_decimal_time(t[0], 0, out.time_ns, digits); !what.empty()) {
    return "expected a header line, a comment or 'TIMESTAMP ...': " + what;
  }
  out.time_digits = digits > 6 ? 9 : 6;
  if (state.relative) out.time_ns += state.last_ns;  // the gap since the previous line's time
  state.last_ns = out.time_ns;
  if (t.size() == 4 && t[1] == "Start" && t[2] == "of" && t[3] == "measurement") return {};
  if (t.size() < 2) return "nothing after the timestamp";
  thread_local Tokens rest;
  rest.assign(t.begin() + 1, t.end());
  std::string what;
  // Event lines CANoe writes between the frames are skipped and counted: "CAN 1 Status:chip status
  // error active", "1 Statistic: D 0 R 0 ...", "1 SV: ...", "Log trigger event", LIN/FlexRay
  // lines, transmit requests ("1 123 TxRq d 8 ...", "CANFD 1 TxRq ..."): anything whose first word
  // is neither a channel number nor CANFD, or whose channel is followed by a "WORD:" event name.
  const bool fd_line = rest[0] == "CANFD";
  const bool channel_line = all_digits(rest[0]);
  const bool event =
      (!fd_line && !channel_line) ||
      (channel_line && rest.size() >= 2 && rest[1].size() > 1 && rest[1].back() == ':') ||
      (rest.size() >= 3 && rest[2] == "TxRq") ||
      (fd_line && rest.size() >= 2 && all_digits(rest[1]) && rest.size() >= 3 && rest[2] != "Rx" &&
       rest[2] != "Tx");
  if (event) {
    ++state.skipped_events;
    return {};
  }
  if (fd_line) {
    what = parse_fd(rest, state.base, out);
  } else {
    out.iface.assign(rest[0].data(), rest[0].size());
    what = parse_classic(rest, state.base, out);
  }
  if (!what.empty()) return what;
  out.frame.timestamp_us = out.time_us();
  is_frame = true;
  return {};
}

bool read_asc_text(std::string_view text, const std::string& file_name,
                   std::vector<LoggedFrame>& out, std::string& error) {
  out.reserve(out.size() + detail::count_lines(text));
  AscState state;
  std::size_t number = 0;
  LoggedFrame f;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::string_view line = detail::next_line(text, pos);
    ++number;
    bool is_frame = false;
    const std::string what = parse_asc_line(line, state, f, is_frame);
    if (!what.empty()) {
      error = file_name + ":" + std::to_string(number) + ": " + what;
      return false;
    }
    if (is_frame) out.push_back(f);
  }
  return true;
}

bool read_asc_log(std::istream& in, const std::string& file_name, std::vector<LoggedFrame>& out,
                  std::string& error) {
  std::string text;
  if (!detail::slurp(in, text)) {
    error = file_name + ": read error";
    return false;
  }
  return read_asc_text(text, file_name, out, error);
}

}  // namespace sftc::sil
