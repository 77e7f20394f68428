#include "replay/decode.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <set>

namespace sftc::replay {
namespace {

std::string format_time(const sil::LoggedFrame& f, std::uint64_t t0, bool absolute,
                        std::uint8_t digits) {
  const bool negative = !absolute && f.time_ns < t0;
  const std::uint64_t ns = absolute ? f.time_ns : (negative ? t0 - f.time_ns : f.time_ns - t0);
  char b[48];
  if (digits == 9) {
    std::snprintf(b, sizeof b, "%s%llu.%09llu", negative ? "-" : "",
                  static_cast<unsigned long long>(ns / 1000000000ULL),
                  static_cast<unsigned long long>(ns % 1000000000ULL));
  } else {
    std::snprintf(b, sizeof b, "%s%llu.%06llu", negative ? "-" : "",
                  static_cast<unsigned long long>(ns / 1000000000ULL),
                  static_cast<unsigned long long>(ns % 1000000000ULL / 1000ULL));
  }
  return b;
}

std::string hex_id(const sil::DbcMessage& m) {
  char b[16];
  std::snprintf(b, sizeof b, m.extended ? "0x%08X" : "0x%03X", static_cast<unsigned>(m.id));
  return b;
}

}  // namespace

std::string format_value(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return "0";
  char b[64];
  const auto res = std::to_chars(b, b + sizeof b, v);
  return std::string(b, res.ptr);
}

namespace {

/// A CSV field: as is, or in double quotes (quotes doubled) when it holds ',', '"' or a line end.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

/// One signal's value: the physical number, or with choices its VAL_ name when the raw value has
/// one (as `cantools decode` prints it; a raw value without a name stays a number).
std::string cell(const sil::DbcSignal& s, const std::uint8_t* data, std::size_t size,
                 bool choices) {
  if (choices && !s.choices.empty() && s.value_type == sil::DbcValueType::kInteger) {
    const auto raw = static_cast<std::int64_t>(sil::dbc_raw_bits(s, data, size));
    const auto it = s.choices.find(raw);
    if (it != s.choices.end()) return csv_field(it->second);
  }
  return format_value(sil::dbc_physical(s, data, size));
}

/// The decoder over any frame supply: next(frame) false at the end. digits 0: the first frame's.
template <class Next>
DecodeStats decode_frames(Next&& next, std::uint8_t digits, const sil::Dbc& dbc,
                          const DecodeOptions& options, std::ostream& csv) {
  DecodeStats stats;
  // Column names: the signal name, MESSAGE.SIGNAL where it is not unique.
  std::map<std::string, int> uses;
  for (const auto& m : dbc.messages) {
    for (const auto& s : m.signals) ++uses[s.name];
  }
  std::vector<std::size_t> first_column(dbc.messages.size());
  std::vector<std::string> columns;
  for (std::size_t i = 0; i < dbc.messages.size(); ++i) {
    first_column[i] = columns.size();
    for (const auto& s : dbc.messages[i].signals) {
      columns.push_back(uses[s.name] > 1 ? dbc.messages[i].name + "." + s.name : s.name);
    }
  }
  if (options.format == CsvFormat::kWide) {
    csv << "t";
    for (const auto& c : columns) csv << ',' << c;
    csv << '\n';
  } else {
    csv << "t,id,message,signal,value\n";
  }
  std::string row;
  std::uint64_t t0 = 0;
  bool first = true;
  sil::LoggedFrame f;
  while (next(f)) {
    if (first) {
      first = false;
      t0 = f.time_ns;
      if (digits == 0) digits = f.time_digits == 9 ? 9 : 6;
    }
    if (f.frame.error || f.frame.rtr) {
      ++stats.error_or_remote;
      continue;
    }
    const sil::DbcMessage* m = dbc.find(f.frame.id, f.frame.extended);
    if (m == nullptr) {
      ++stats.not_in_dbc;
      ++stats.unknown_ids[f.frame.id];
      continue;
    }
    if (f.frame.len < m->length) {
      ++stats.too_short;
      continue;
    }
    ++stats.decoded;
    const std::string t = format_time(f, t0, options.absolute_time, digits);
    const auto index = static_cast<std::size_t>(m - dbc.messages.data());
    if (options.format == CsvFormat::kWide) {
      row = t;
      for (std::size_t c = 0; c < first_column[index]; ++c) row += ',';
      for (const auto& s : m->signals) {
        row += ',';
        if (m->carries(s, f.frame.data.data(), f.frame.len))
          row += cell(s, f.frame.data.data(), f.frame.len, options.choices);
      }
      for (std::size_t c = first_column[index] + m->signals.size(); c < columns.size(); ++c)
        row += ',';
      csv << row << '\n';
    } else {
      const std::string id = hex_id(*m);
      for (const auto& s : m->signals) {
        if (!m->carries(s, f.frame.data.data(), f.frame.len)) continue;
        csv << t << ',' << id << ',' << m->name << ',' << s.name << ','
            << cell(s, f.frame.data.data(), f.frame.len, options.choices) << '\n';
      }
    }
  }
  return stats;
}

}  // namespace

DecodeStats decode_log(const std::vector<sil::LoggedFrame>& log, const sil::Dbc& dbc,
                       const DecodeOptions& options, std::ostream& csv) {
  std::uint8_t digits = 6;
  for (const auto& f : log) {
    if (f.time_digits == 9) digits = 9;
  }
  std::size_t k = 0;
  const auto next = [&](sil::LoggedFrame& f) {
    if (k == log.size()) return false;
    f = log[k++];
    return true;
  };
  return decode_frames(next, digits, dbc, options, csv);
}

DecodeStats decode_source(sil::FrameSource& source, const sil::Dbc& dbc,
                          const DecodeOptions& options, std::ostream& csv) {
  return decode_frames([&](sil::LoggedFrame& f) { return source.next(f); }, 0, dbc, options, csv);
}

std::string describe_skipped(const DecodeStats& s) {
  std::string out;
  if (s.not_in_dbc > 0) {
    out += std::to_string(s.not_in_dbc) + " frames with ids not in the DBC (";
    bool first = true;
    for (const auto& [id, n] : s.unknown_ids) {
      char b[32];
      std::snprintf(b, sizeof b, "%s0x%X: %zu", first ? "" : ", ", static_cast<unsigned>(id), n);
      out += b;
      first = false;
    }
    out += ")";
  }
  if (s.too_short > 0)
    out += std::string(out.empty() ? "" : "; ") + std::to_string(s.too_short) +
           " frames shorter than their DBC message";
  if (s.error_or_remote > 0)
    out += std::string(out.empty() ? "" : "; ") + std::to_string(s.error_or_remote) +
           " error/remote frames";
  return out;
}

}  // namespace sftc::replay
