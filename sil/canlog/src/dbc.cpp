#include "canlog/dbc.hpp"

#include <cstring>
#include <fstream>
#include <istream>
#include <set>
#include <sstream>

namespace sftc::sil {
namespace {

constexpr std::uint32_t kDbcExtendedFlag = 0x80000000U;
// Vector's DBC editor keeps signals of no message in this pseudo-message (id 0xC0000000).
constexpr std::uint64_t kIndependentSignalsId = 0xC0000000ULL;
constexpr const char* kIndependentSignalsName = "VECTOR__INDEPENDENT_SIG_MSG";

enum class Kind : std::uint8_t { kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  Kind kind = Kind::kEnd;
  std::string text;
  std::size_t line = 0;
  std::size_t column = 0;
};

bool ident_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
}
bool digit(char c) {
  return c >= '0' && c <= '9';
}

std::vector<Token> tokenize(const std::string& s, std::string& error) {
  std::vector<Token> out;
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < s.size();) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    // A line whose first non-blank characters are "//" is a comment (written by some exporters).
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/' &&
        s.find_first_not_of(" \t\r\f\v", line_start) == i) {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    Token t;
    t.line = line;
    t.column = i - line_start;
    const std::size_t start = i;
    if (ident_start(c)) {
      while (i < s.size() && (ident_start(s[i]) || digit(s[i]))) ++i;
      t.kind = Kind::kIdent;
    } else if (digit(c) || ((c == '-' || c == '+' || c == '.') && i + 1 < s.size() &&
                            (digit(s[i + 1]) || (s[i + 1] == '.' && c != '.')))) {
      if (c == '-' || c == '+') ++i;
      while (i < s.size() && (digit(s[i]) || s[i] == '.')) ++i;
      if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        std::size_t j = i + 1;
        if (j < s.size() && (s[j] == '-' || s[j] == '+')) ++j;
        if (j < s.size() && digit(s[j])) {
          i = j;
          while (i < s.size() && digit(s[i])) ++i;
        }
      }
      t.kind = Kind::kNumber;
    } else if (c == '"') {
      ++i;
      std::string text;
      while (i < s.size() && s[i] != '"') {
        if (s[i] == '\\' && i + 1 < s.size()) ++i;
        if (s[i] == '\n') {
          ++line;
          line_start = i + 1;
        }
        text += s[i++];
      }
      if (i >= s.size()) {
        error = std::to_string(t.line) + ": string opened here is never closed";
        return {};
      }
      ++i;
      t.kind = Kind::kString;
      t.text = std::move(text);
      out.push_back(std::move(t));
      continue;
    } else {
      ++i;
      t.kind = Kind::kPunct;
    }
    t.text = s.substr(start, i - start);
    out.push_back(std::move(t));
  }
  Token end;
  end.line = line;
  out.push_back(end);
  return out;
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, Dbc& out) : t_(std::move(tokens)), out_(out) {}

  /// Empty on success, else "LINE: what".
  std::string run() {
    try {
      while (peek().kind != Kind::kEnd) statement();
      apply_frame_format();
      check_multiplexing();
    } catch (const std::string& what) {
      return what;
    }
    return {};
  }

 private:
  const Token& peek(std::size_t ahead = 0) const {
    return t_[std::min(pos_ + ahead, t_.size() - 1)];
  }
  const Token& next() {
    const Token& t = t_[pos_];
    if (pos_ + 1 < t_.size()) ++pos_;
    return t;
  }
  [[noreturn]] void fail(const Token& at, const std::string& what) const {
    throw std::to_string(at.line) + ": " + what;
  }
  static std::string describe(const Token& t) {
    return t.kind == Kind::kEnd ? "the end of the file" : "'" + t.text + "'";
  }
  void expect_punct(const char* p) {
    const Token& t = next();
    if (t.kind != Kind::kPunct || t.text != p)
      fail(t, std::string("expected '") + p + "', got " + describe(t));
  }
  std::string ident(const char* what) {
    const Token& t = next();
    if (t.kind != Kind::kIdent) fail(t, std::string("expected ") + what + ", got " + describe(t));
    return t.text;
  }
  double number(const char* what) {
    const Token& t = next();
    if (t.kind != Kind::kNumber) fail(t, std::string("expected ") + what + ", got " + describe(t));
    char* end = nullptr;
    const double v = std::strtod(t.text.c_str(), &end);
    if (end == nullptr || *end != '\0')
      fail(t, std::string(what) + " '" + t.text + "' is not a number");
    return v;
  }
  std::uint64_t integer(const char* what) {
    const Token& t = next();
    if (t.kind != Kind::kNumber || !digit(t.text[0])) {
      fail(t, std::string("expected ") + what + " (an unsigned integer), got " + describe(t));
    }
    std::uint64_t v = 0;
    for (char c : t.text) {
      if (!digit(c) || v > (UINT64_MAX - 9U) / 10U)
        fail(t, std::string(what) + " '" + t.text + "' is not an unsigned integer");
      v = v * 10U + static_cast<std::uint64_t>(c - '0');
    }
    return v;
  }
  std::string string(const char* what) {
    const Token& t = next();
    if (t.kind != Kind::kString)
      fail(t, std::string("expected ") + what + " (a quoted string), got " + describe(t));
    return t.text;
  }
  void skip_to_semicolon(const Token& start) {
    while (peek().kind != Kind::kEnd && !(peek().kind == Kind::kPunct && peek().text == ";"))
      next();
    if (peek().kind == Kind::kEnd) fail(start, "'" + start.text + "' statement has no closing ';'");
    next();
  }
  void skip_to_column_zero() {
    while (peek().kind != Kind::kEnd && peek().column != 0) next();
  }

  void statement() {
    const Token& key = next();
    if (key.kind != Kind::kIdent) fail(key, "expected a DBC keyword, got " + describe(key));
    const std::string& k = key.text;
    if (k == "VERSION") {
      string("the version");
    } else if (k == "NS_" || k == "BS_" || k == "BU_") {
      skip_to_column_zero();
    } else if (k == "BO_") {
      message(key);
    } else if (k == "SG_") {
      signal(key);
    } else if (k == "VAL_") {
      values(key);
    } else if (k == "SIG_VALTYPE_") {
      value_type(key);
    } else if (k == "BA_DEF_") {
      attribute_definition(key);
    } else if (k == "BA_DEF_DEF_") {
      attribute_default(key);
    } else if (k == "BA_") {
      attribute(key);
    } else if (k == "SG_MUL_VAL_") {
      fail(key, "extended multiplexing (SG_MUL_VAL_) is not supported");
    } else if (kIgnored.count(k) != 0U) {
      skip_to_semicolon(key);
    } else {
      fail(key, "unknown DBC keyword '" + k + "'");
    }
  }

  void message(const Token& key) {
    DbcMessage m;
    m.line = key.line;
    const std::uint64_t raw_id = integer("the message id");
    m.name = ident("the message name");
    skipping_ = raw_id == kIndependentSignalsId || m.name == kIndependentSignalsName;
    if (skipping_) {  // its signals are read and dropped below; nothing refers to it on the bus
      expect_punct(":");
      integer("the message length");
      ident("the sender");
      return;
    }
    if (raw_id > 0xFFFFFFFFULL)
      fail(key, "message id " + std::to_string(raw_id) + " does not fit 32 bits");
    m.extended = (raw_id & kDbcExtendedFlag) != 0U;
    m.id = static_cast<std::uint32_t>(raw_id & ~static_cast<std::uint64_t>(kDbcExtendedFlag));
    if (m.id > (m.extended ? 0x1FFFFFFFU : 0x7FFU)) {
      fail(key, "message id " + std::to_string(raw_id) + " is out of range for a" +
                    (m.extended ? "n extended" : " standard") + " id");
    }
    expect_punct(":");
    const std::uint64_t length = integer("the message length");
    if (length > 64U)
      fail(key,
           "message " + m.name + " is " + std::to_string(length) + " bytes, at most 64 allowed");
    m.length = static_cast<unsigned>(length);
    m.sender = ident("the sender");
    if (out_.find(m.id, m.extended) != nullptr)
      fail(key, "message id " + std::to_string(raw_id) + " is defined twice");
    out_.messages.push_back(std::move(m));
    frame_format_.emplace_back();
  }

  void signal(const Token& key) {
    if (out_.messages.empty() && !skipping_) fail(key, "SG_ before any BO_");
    DbcMessage skipped;
    DbcMessage& m = skipping_ ? skipped : out_.messages.back();
    DbcSignal s;
    s.name = ident("the signal name");
    if (peek().kind == Kind::kIdent) {  // simple multiplexing: M (the switch) or mN
      const std::string& mux = next().text;
      if (mux == "M") {
        s.multiplexer = true;
      } else if (mux.size() >= 2 && mux[0] == 'm' &&
                 mux.find_first_not_of("0123456789", 1) == std::string::npos && mux.size() <= 10) {
        s.multiplexed = true;
        s.multiplex_value = std::stoull(mux.substr(1));
      } else if (mux.size() >= 3 && mux[0] == 'm' && mux.back() == 'M') {
        fail(key, "signal " + s.name + " is " + mux +
                      ": extended multiplexing (a multiplexed multiplexer, SG_MUL_VAL_) is not "
                      "supported");
      } else {
        fail(key, "signal " + s.name + ": expected M or mN (multiplexing) or ':', got " + mux);
      }
    }
    expect_punct(":");
    const std::uint64_t start = integer("the start bit");
    expect_punct("|");
    const std::uint64_t length = integer("the signal length");
    expect_punct("@");
    const Token& order = next();
    if (order.kind != Kind::kNumber || (order.text != "0" && order.text != "1")) {
      fail(order, "byte order must be @0 (Motorola) or @1 (Intel), got " + describe(order));
    }
    const Token& sign = next();
    if (sign.kind != Kind::kPunct || (sign.text != "+" && sign.text != "-")) {
      fail(sign, "expected the sign '+' or '-' after the byte order, got " + describe(sign));
    }
    expect_punct("(");
    s.scale = number("the scale");
    expect_punct(",");
    s.offset = number("the offset");
    expect_punct(")");
    expect_punct("[");
    s.min = number("the minimum");
    expect_punct("|");
    s.max = number("the maximum");
    expect_punct("]");
    s.unit = string("the unit");
    while (peek().kind != Kind::kEnd && peek().line == key.line && peek().column != 0) {
      const Token& r = next();
      if (r.kind == Kind::kIdent)
        s.receivers.push_back(r.text);
      else if (!(r.kind == Kind::kPunct && r.text == ","))
        fail(r, "expected a receiver name, got " + describe(r));
    }
    if (length < 1 || length > 64)
      fail(key, "signal " + s.name + " is " + std::to_string(length) + " bits, expected 1..64");
    s.start_bit = static_cast<unsigned>(start > 1023 ? 1023 : start);
    s.length = static_cast<unsigned>(length);
    s.little_endian = order.text == "1";
    s.is_signed = sign.text == "-";
    if (skipping_) return;
    if (!fits(s, m.length)) {
      fail(key, "signal " + s.name + " (start bit " + std::to_string(start) + ", " +
                    std::to_string(length) + " bits) does not fit the " + std::to_string(m.length) +
                    "-byte message " + m.name);
    }
    for (const auto& other : m.signals) {
      if (other.name == s.name) fail(key, "signal " + s.name + " is defined twice in " + m.name);
    }
    if (s.multiplexer) {
      for (const auto& other : m.signals) {
        if (other.multiplexer) {
          fail(key, "message " + m.name + " has two multiplexer signals (" + other.name + ", " +
                        s.name + "): extended multiplexing (SG_MUL_VAL_) is not supported");
        }
      }
    }
    m.signals.push_back(std::move(s));
  }

  /// Every message with mN signals has its M signal.
  void check_multiplexing() const {
    for (const auto& m : out_.messages) {
      bool has_m = false, has_n = false;
      for (const auto& s : m.signals) {
        has_m = has_m || s.multiplexer;
        has_n = has_n || s.multiplexed;
      }
      if (has_n && !has_m) {
        throw std::to_string(m.line) + ": message " + m.name +
            " has multiplexed (mN) signals but no multiplexer (M) signal";
      }
    }
  }

  static bool fits(const DbcSignal& s, unsigned message_length) {
    const unsigned bits = 8U * message_length;
    if (s.little_endian) return s.start_bit + s.length <= bits;
    unsigned pos = s.start_bit;
    for (unsigned i = 0; i < s.length; ++i) {
      if (pos >= bits) return false;
      if (i + 1 < s.length) pos = (pos % 8U == 0U) ? pos + 15U : pos - 1U;
    }
    return true;
  }

  DbcSignal* find_signal(const Token& at, std::uint64_t raw_id, const std::string& name) {
    DbcSignal* s = lookup_signal(raw_id, name);
    if (s == nullptr) fail(at, "no signal " + name + " in message " + std::to_string(raw_id));
    return s;
  }
  DbcSignal* lookup_signal(std::uint64_t raw_id, const std::string& name) {
    const auto id =
        static_cast<std::uint32_t>(raw_id & ~static_cast<std::uint64_t>(kDbcExtendedFlag));
    for (auto& m : out_.messages) {
      if (m.id != id || m.extended != ((raw_id & kDbcExtendedFlag) != 0U)) continue;
      for (auto& s : m.signals) {
        if (s.name == name) return &s;
      }
    }
    return nullptr;
  }

  void values(const Token& key) {
    if (peek().kind != Kind::kNumber) {  // a value table of an environment variable
      skip_to_semicolon(key);
      return;
    }
    const std::uint64_t id = integer("the message id");
    const std::string name = ident("the signal name");
    DbcSignal* s = lookup_signal(id, name);
    if (s == nullptr) {  // as cantools and CANdb++ do: the table is dropped, the DBC is read
      if (id != kIndependentSignalsId) {
        out_.warnings.push_back(std::to_string(key.line) + ": VAL_ for no signal " + name +
                                " in message " + std::to_string(id) + " (ignored)");
      }
      skip_to_semicolon(key);
      return;
    }
    while (!(peek().kind == Kind::kPunct && peek().text == ";")) {
      if (peek().kind == Kind::kEnd) fail(key, "VAL_ statement has no closing ';'");
      const double v = number("a value");
      s->choices[static_cast<std::int64_t>(v)] = string("the value's name");
    }
    next();
  }

  void value_type(const Token& key) {
    const std::uint64_t id = integer("the message id");
    const std::string name = ident("the signal name");
    if (peek().kind == Kind::kPunct && peek().text == ":") next();
    const std::uint64_t type = integer("the value type");
    expect_punct(";");
    if (id == kIndependentSignalsId) return;
    DbcSignal* s = find_signal(key, id, name);
    if (type == 1 && s->length == 32) {
      s->value_type = DbcValueType::kFloat32;
    } else if (type == 2 && s->length == 64) {
      s->value_type = DbcValueType::kFloat64;
    } else if (type != 0) {
      fail(key, "SIG_VALTYPE_ " + std::to_string(type) + " of " + name + " needs a " +
                    (type == 1 ? "32" : "64") + "-bit signal (1 float, 2 double)");
    }
  }

  // VFrameFormat: BA_DEF_ BO_ "VFrameFormat" ENUM "a","b",...; BA_DEF_DEF_ and BA_ pick one.
  void attribute_definition(const Token& key) {
    if (peek().kind == Kind::kIdent) next();  // BU_, BO_, SG_, EV_
    if (peek().kind == Kind::kString && peek().text == "VFrameFormat" && peek(1).text == "ENUM") {
      next();
      next();
      while (peek().kind == Kind::kString) {
        frame_format_names_.push_back(next().text);
        if (peek().kind == Kind::kPunct && peek().text == ",") next();
      }
    }
    skip_to_semicolon(key);
  }
  void attribute_default(const Token& key) {
    if (peek().kind == Kind::kString && peek().text == "VFrameFormat") {
      next();
      if (peek().kind == Kind::kString) frame_format_default_ = peek().text;
    }
    skip_to_semicolon(key);
  }
  void attribute(const Token& key) {
    if (peek().kind == Kind::kString && peek().text == "VFrameFormat" && peek(1).text == "BO_") {
      next();
      next();
      const std::uint64_t raw_id = integer("the message id");
      const Token& v = next();
      for (std::size_t i = 0; i < out_.messages.size(); ++i) {
        const DbcMessage& m = out_.messages[i];
        if (m.id == (raw_id & 0x7FFFFFFFU) && m.extended == ((raw_id & kDbcExtendedFlag) != 0U)) {
          frame_format_[i] = v.text;
        }
      }
    }
    skip_to_semicolon(key);
  }
  void apply_frame_format() {
    for (std::size_t i = 0; i < out_.messages.size(); ++i) {
      std::string name = frame_format_[i].empty() ? frame_format_default_ : frame_format_[i];
      if (!name.empty() && digit(name[0])) {
        const auto index = static_cast<std::size_t>(std::strtoul(name.c_str(), nullptr, 10));
        name = index < frame_format_names_.size() ? frame_format_names_[index] : "";
      }
      out_.messages[i].fd = name.size() >= 3 && name.compare(name.size() - 3, 3, "_FD") == 0;
    }
  }

  static inline const std::set<std::string> kIgnored{"CM_",          "BA_DEF_REL_",
                                                     "BA_REL_",      "BA_DEF_DEF_REL_",
                                                     "BU_SG_REL_",   "BU_EV_REL_",
                                                     "BU_BO_REL_",   "VAL_TABLE_",
                                                     "BO_TX_BU_",    "EV_",
                                                     "ENVVAR_DATA_", "SGTYPE_",
                                                     "SGTYPE_VAL_",  "BA_DEF_SGTYPE_",
                                                     "BA_SGTYPE_",   "SIG_TYPE_REF_",
                                                     "SIG_GROUP_",   "CAT_DEF_",
                                                     "CAT_",         "FILTER"};

  std::vector<Token> t_;
  std::size_t pos_ = 0;
  bool skipping_ = false;  ///< inside VECTOR__INDEPENDENT_SIG_MSG
  Dbc& out_;
  std::vector<std::string> frame_format_;  ///< per message: BA_ value, empty if none
  std::vector<std::string> frame_format_names_;
  std::string frame_format_default_;
};

}  // namespace

const DbcMessage* Dbc::find(std::uint32_t id, bool extended) const {
  for (const auto& m : messages) {
    if (m.id == id && m.extended == extended) return &m;
  }
  return nullptr;
}

const DbcSignal* DbcMessage::multiplexer() const {
  for (const auto& s : signals) {
    if (s.multiplexer) return &s;
  }
  return nullptr;
}

bool DbcMessage::carries(const DbcSignal& s, const std::uint8_t* data, std::size_t size) const {
  if (!s.multiplexed) return true;
  const DbcSignal* m = multiplexer();
  if (m == nullptr) return false;
  std::uint64_t raw = dbc_raw_bits(*m, data, size);
  if (m->length < 64) raw &= (std::uint64_t{1} << m->length) - 1U;  // a signed switch as unsigned
  return raw == s.multiplex_value;
}

std::string parse_dbc(std::istream& in, const std::string& file_name, Dbc& out) {
  std::stringstream text;
  text << in.rdbuf();
  std::string error;
  std::vector<Token> tokens = tokenize(text.str(), error);
  if (!error.empty()) return file_name + ":" + error;
  out = Dbc{};
  Parser parser(std::move(tokens), out);
  const std::string what = parser.run();
  for (auto& w : out.warnings) w = file_name + ":" + w;
  return what.empty() ? what : file_name + ":" + what;
}

std::string read_dbc_file(const std::string& path, Dbc& out) {
  std::ifstream in(path);
  if (!in) return path + ": cannot open";
  return parse_dbc(in, path, out);
}

std::uint64_t dbc_raw_bits(const DbcSignal& s, const std::uint8_t* data, std::size_t size) {
  std::uint64_t raw = 0;
  if (s.little_endian) {
    for (unsigned i = 0; i < s.length; ++i) {
      const unsigned pos = s.start_bit + i;
      if (pos / 8U >= size) break;
      raw |= static_cast<std::uint64_t>((data[pos / 8U] >> (pos % 8U)) & 1U) << i;
    }
  } else {
    unsigned pos = s.start_bit;
    for (unsigned i = 0; i < s.length; ++i) {
      const unsigned bit = pos / 8U < size ? (data[pos / 8U] >> (pos % 8U)) & 1U : 0U;
      raw = (raw << 1U) | bit;
      pos = (pos % 8U == 0U) ? pos + 15U : pos - 1U;
    }
  }
  if (s.is_signed && s.value_type == DbcValueType::kInteger && s.length < 64 &&
      ((raw >> (s.length - 1U)) & 1U) != 0U) {
    raw |= ~std::uint64_t{0} << s.length;
  }
  return raw;
}

double dbc_physical(const DbcSignal& s, const std::uint8_t* data, std::size_t size) {
  const std::uint64_t raw = dbc_raw_bits(s, data, size);
  double value = 0.0;
  switch (s.value_type) {
    case DbcValueType::kFloat32: {
      const auto bits = static_cast<std::uint32_t>(raw);
      float f = 0.0F;
      std::memcpy(&f, &bits, sizeof f);
      value = static_cast<double>(f);
      break;
    }
    case DbcValueType::kFloat64:
      std::memcpy(&value, &raw, sizeof value);
      break;
    case DbcValueType::kInteger:
      value = s.is_signed ? static_cast<double>(static_cast<std::int64_t>(raw))
                          : static_cast<double>(raw);
      break;
  }
  return value * s.scale + s.offset;
}

}  // namespace sftc::sil
