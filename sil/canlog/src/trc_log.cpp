// PEAK TRC (PCAN-View, PCAN-Explorer; PEAK's "PCAN-Trace file format" description), versions 1.0 to
// 2.1, read line by line:
//   ;$FILEVERSION=1.1            header lines start with ';' ($STARTTIME: days since 1899-12-30,
//                                kept as an ASC-style date in LogStats::start_date)
//   1.0   "     1)      1841    0001    8  00 11 ..."            N) O ID DLC DATA
//   1.1   "     1)      1841.4  Rx         0001  8  00 11 ..."    N) O TYPE ID DLC DATA
//   1.2   "     1)      1841.365 1  Rx     0001  8  00 11 ..."    N) O BUS TYPE ID DLC DATA
//   1.3   "     1)      1841.365 1  Rx     0001 -  8  00 11 ..."  N) O BUS TYPE ID - DLC DATA
//   2.x   "      1      1841.365 DT 1      0001 Rx -  8  00 11"  the ;$COLUMNS= order (2.0 default
//         N,O,T,I,d,l,D; 2.1 default N,O,T,B,I,d,R,L,D): N number, O offset, T type, B bus, I id,
//         d Rx/Tx, R reserved, L DLC, l data length, D data bytes (last).
// The time offset (ms) becomes LoggedFrame::time_ns (relative to the start, as python-can reads
// it); an id of more than 4 hex digits is extended; the bus number is LoggedFrame::iface ("1" when
// the version has no bus column). 1.x types: Rx, Tx (data; "RTR" as data = remote), Error (an error
// frame); 2.x types: DT data, FD / FB (BRS) / FE (ESI) / BI (BRS+ESI) CAN FD, RR remote, ER error
// frame. Other records (1.x Warng, bus-info id FFFFFFFF; 2.x ST, EC, EV, ...) are skipped and
// counted in LogStats::skipped_events. Anything else is an error "FILE:LINE: what".
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "frame_sources.hpp"
#include "log_text.hpp"

namespace sftc::sil::detail {
namespace {

using Tokens = std::vector<std::string_view>;

std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

/// Milliseconds "1841", "1841.4", "1841.365" to ns.
bool parse_ms(std::string_view s, std::uint64_t& ns) {
  const std::size_t dot = s.find('.');
  std::uint64_t whole = 0, frac = 0;
  const std::string_view w = s.substr(0, dot);
  if (!parse_unsigned(w, 10, 12, whole)) return false;
  std::size_t digits = 0;
  if (dot != std::string_view::npos) {
    const std::string_view f = s.substr(dot + 1);
    if (f.empty() || f.size() > 6 || !parse_unsigned(f, 10, 6, frac)) return false;
    digits = f.size();
  }
  for (std::size_t i = digits; i < 6; ++i) frac *= 10U;
  ns = whole * 1000000ULL + frac;
  return true;
}

enum Column : std::uint8_t {
  kNumber,
  kOffset,
  kType,
  kBus,
  kId,
  kDir,
  kReserved,
  kDlc,
  kLen,
  kData
};
constexpr std::size_t kColumns = 10;
constexpr std::size_t kAbsent = 0xFF;

class TrcSource final : public FrameSource {
 public:
  TrcSource(std::unique_ptr<BufferedInput> in, std::string name)
      : FrameSource(std::move(name), LogFormat::kTrc), in_(std::move(in)) {
    set_version(10);
  }
  std::uint64_t offset() const override { return in_->offset(); }

  bool next(LoggedFrame& out) override {
    std::string_view line;
    while (in_->next_line(line)) {
      ++line_;
      const std::string_view s = trim(line);
      if (s.empty()) continue;
      if (s[0] == ';') {
        if (std::string what = header(s); !what.empty()) return fail(what);
        continue;
      }
      split_tokens(s, t_);
      bool is_frame = false;
      if (std::string what = message(out, is_frame); !what.empty()) return fail(what);
      if (is_frame) return true;
    }
    if (in_->line_too_long()) {
      error_ = name_ + ":" + std::to_string(line_ + 1) + ": " + in_->error();
    } else if (!in_->error().empty()) {
      error_ = name_ + ": " + in_->error();
    }
    return false;
  }

 private:
  bool fail(const std::string& what) {
    error_ = name_ + ":" + std::to_string(line_) + ": " + what;
    return false;
  }

  /// Columns of a version without ;$COLUMNS (version as 10 * major + minor).
  void set_version(int version) {
    version_ = version;
    col_.fill(kAbsent);
    std::size_t i = 0;
    const auto put = [&](Column c) { col_[c] = i++; };
    put(kNumber);
    put(kOffset);
    switch (version) {
      case 10:
        break;
      case 11:
        put(kType);
        break;
      case 12:
      case 13:
        put(kBus);
        put(kType);
        break;
      case 20:
        put(kType);
        break;
      default:  // 2.1
        put(kType);
        put(kBus);
        break;
    }
    put(kId);
    if (version == 13) put(kReserved);
    if (version >= 20) put(kDir);
    if (version == 21) put(kReserved);
    put(version == 20 ? kLen : kDlc);
    put(kData);
  }

  std::string header(std::string_view s) {
    const auto value = [&](std::string_view key) -> std::string_view {
      if (s.substr(0, key.size()) != key) return {};
      return trim(s.substr(key.size()));
    };
    if (const std::string_view v = value(";$FILEVERSION="); !v.empty()) {
      if (v == "1.0" || v == "1.1" || v == "1.2" || v == "1.3" || v == "2.0" || v == "2.1") {
        set_version((v[0] - '0') * 10 + (v[2] - '0'));
        return {};
      }
      return "TRC file version " + quoted(v) + " is not 1.0 .. 2.1";
    }
    if (const std::string_view v = value(";$STARTTIME="); !v.empty()) {
      stats_.start_date = start_date(v);
      return {};
    }
    if (const std::string_view v = value(";$COLUMNS="); !v.empty()) {
      if (version_ < 20)
        return "$COLUMNS in a version " + std::to_string(version_ / 10) + "." +
               std::to_string(version_ % 10) + " file";
      col_.fill(kAbsent);
      std::size_t i = 0;
      for (std::size_t k = 0; k < v.size(); ++k) {
        const char c = v[k];
        if (c == ',' || c == ' ') continue;
        static constexpr std::string_view kLetters = "NOTBIdRLlD";
        const std::size_t which = kLetters.find(c);
        if (which == std::string_view::npos)
          return "$COLUMNS letter " + quoted(std::string(1, c)) +
                 " is not one of N,O,T,B,I,d,R,L,l,D";
        col_[which] = i++;
      }
      if (col_[kOffset] == kAbsent || col_[kType] == kAbsent || col_[kId] == kAbsent ||
          (col_[kDlc] == kAbsent && col_[kLen] == kAbsent)) {
        return "$COLUMNS lacks O, T, I or L/l";
      }
      if (col_[kData] != kAbsent && col_[kData] + 1 != i) return "$COLUMNS: D must be the last";
      return {};
    }
    return {};  // comments
  }

  /// $STARTTIME (days since 1899-12-30, fractional, the recorder's wall clock) as an ASC date line
  /// says it ("Thu Jan 02 02:07:01.289 PM 2003"), so convert to ASC writes it back; "" when it is
  /// not a number of days after 1970.
  static std::string start_date(std::string_view v) {
    const std::string text(v);
    char* end = nullptr;
    const double days = std::strtod(text.c_str(), &end);
    constexpr double kUnixEpochDays = 25569.0;  // 1970-01-01
    if (end == text.c_str() || *end != '\0' || !(days >= kUnixEpochDays && days < 2958466.0))
      return {};
    const long long ms = std::llround((days - kUnixEpochDays) * 86400000.0);
    const std::time_t s = static_cast<std::time_t>(ms / 1000);
    std::tm t{};
    gmtime_r(&s, &t);
    char head[64], tail[16], out[96];
    std::strftime(head, sizeof head, "%a %b %d %I:%M:%S", &t);
    std::strftime(tail, sizeof tail, "%p %Y", &t);
    std::snprintf(out, sizeof out, "%s.%03lld %s", head, ms % 1000, tail);
    return out;
  }

  const std::string_view* column(Column c) const {
    const std::size_t i = col_[c];
    return i < t_.size() ? &t_[i] : nullptr;
  }

  std::string message(LoggedFrame& out, bool& is_frame) {
    out = LoggedFrame{};
    const bool v1 = version_ < 20;
    if (v1 && (t_[0].size() < 2 || t_[0].back() != ')'))
      return "message number " + quoted(t_[0]) + " does not end in ')'";
    const std::string_view* offset = column(kOffset);
    if (offset == nullptr || !parse_ms(*offset, out.time_ns))
      return "time offset " + quoted(offset == nullptr ? "" : *offset) +
             " is not milliseconds (DIGITS[.FRACTION])";
    out.time_digits = out.time_ns % 1000U == 0 ? 6 : 9;  // 0.000001 ms is 1 ns
    out.frame.timestamp_us = out.time_us();
    if (const std::string_view* bus = column(kBus); bus != nullptr) {
      std::uint64_t n = 0;
      if (!parse_unsigned(*bus, 10, 3, n)) return "bus " + quoted(*bus) + " is not a number";
      out.iface.assign(bus->data(), bus->size());
    } else {
      out.iface = "1";
    }
    hal::CanFrame& f = out.frame;
    bool remote = false;
    std::string_view type = v1 && version_ == 10 ? std::string_view("Rx") : std::string_view{};
    if (const std::string_view* tt = column(kType); tt != nullptr) type = *tt;
    if (v1) {
      if (type == "Rx" || type == "Tx") {
        if (version_ > 10) out.direction = type == "Rx" ? Direction::kRx : Direction::kTx;
      } else if (type == "Error") {
        return error_frame(out, is_frame);
      } else {
        ++stats_.skipped_events;  // Warng, and what newer writers add
        return {};
      }
    } else {
      if (type == "DT") {
      } else if (type == "FD" || type == "FB" || type == "FE" || type == "BI") {
        f.fd = true;
        f.brs = type == "FB" || type == "BI";
        f.esi = type == "FE" || type == "BI";
      } else if (type == "RR") {
        remote = true;
      } else if (type == "ER") {
        return error_frame(out, is_frame);
      } else {
        ++stats_.skipped_events;  // ST status, EC error counters, EV events, ...
        return {};
      }
      if (const std::string_view* d = column(kDir); d != nullptr) {
        if (*d == "Rx") {
          out.direction = Direction::kRx;
        } else if (*d == "Tx") {
          out.direction = Direction::kTx;
        } else {
          return "direction must be Rx or Tx, got " + quoted(*d);
        }
      }
    }
    const std::string_view* id = column(kId);
    if (id == nullptr) return "line ends before the id";
    std::uint64_t v = 0;
    if (!parse_unsigned(*id, 16, 8, v)) return "id " + quoted(*id) + " is not hex";
    if (v1 && v == 0xFFFFFFFFULL) {  // bus information, not a frame
      ++stats_.skipped_events;
      return {};
    }
    f.extended = id->size() > 4;
    if (v > (f.extended ? hal::kMaxExtendedId : hal::kMaxStandardId))
      return (f.extended ? "extended id " : "standard id ") + quoted(*id) + " is out of range";
    f.id = static_cast<std::uint32_t>(v);
    const bool by_dlc = col_[kDlc] != kAbsent;
    const std::string_view* n = column(by_dlc ? kDlc : kLen);
    std::uint64_t count = 0;
    if (n == nullptr || !parse_unsigned(*n, 10, 2, count) || (by_dlc && count > 15U) || count > 64U)
      return std::string(by_dlc ? "DLC " : "data length ") + quoted(n == nullptr ? "" : *n) +
             (by_dlc ? " is not 0..15" : " is not 0..64");
    std::size_t len = count;
    if (by_dlc && f.fd) len = hal::dlc_to_len(static_cast<std::uint8_t>(count));
    if (!by_dlc && f.fd && hal::dlc_to_len(hal::len_to_dlc(static_cast<std::uint8_t>(len))) != len)
      return "data length " + quoted(*n) + " is not a CAN FD length";
    if (!f.fd && len > hal::kMaxClassicLen)
      return "classic frame of " + std::to_string(len) + " bytes";
    f.len = static_cast<std::uint8_t>(len);
    const std::size_t first = col_[kData];
    if (remote || (v1 && first < t_.size() && t_[first] == "RTR")) {
      f.rtr = true;
      is_frame = true;
      return {};
    }
    const std::size_t have = first == kAbsent || first > t_.size() ? 0 : t_.size() - first;
    if (have < len)
      return "expected " + std::to_string(len) + " data bytes, found " + std::to_string(have);
    for (std::size_t i = 0; i < len; ++i) {
      const std::string_view b = t_[first + i];
      if (b.size() != 2 || hex_value(b[0]) < 0 || hex_value(b[1]) < 0)
        return "data byte " + quoted(b) + " is not two hex digits";
      f.data[i] = static_cast<std::uint8_t>(hex_value(b[0]) * 16 + hex_value(b[1]));
    }
    if (have > len && !v1)  // 1.x may add a text ("BUSHEAVY") after the bytes; 2.x may not
      return "unexpected " + quoted(t_[first + len]) + " after " + std::to_string(len) +
             " data bytes";
    is_frame = true;
    return {};
  }

  /// An error frame (its details, type and counters, are not kept), as the ASC reader makes one.
  static std::string error_frame(LoggedFrame& out, bool& is_frame) {
    out.frame.error = true;
    out.frame.extended = true;
    out.frame.id = 0x80U;  // CAN_ERR_BUSERROR
    is_frame = true;
    return {};
  }

  std::unique_ptr<BufferedInput> in_;
  std::size_t line_ = 0;
  int version_ = 10;
  std::array<std::size_t, kColumns> col_{};
  Tokens t_;
};

}  // namespace

std::unique_ptr<FrameSource> make_trc_source(std::unique_ptr<BufferedInput> in, std::string name) {
  return std::make_unique<TrcSource>(std::move(in), std::move(name));
}

}  // namespace sftc::sil::detail
