#include "sil/candump_log.hpp"

#include <cctype>
#include <cstdio>
#include <istream>

namespace sftc::sil {
namespace {

constexpr std::uint8_t kFlagBrs = 0x1U;
constexpr std::uint8_t kFlagEsi = 0x2U;
constexpr std::uint32_t kErrorFlag = 0x20000000U;  // CAN_ERR_FLAG in an 8-digit id

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool parse_hex(const std::string& s, std::uint64_t& value) {
  if (s.empty() || s.size() > 16) return false;
  value = 0;
  for (char c : s) {
    const int v = hex_value(c);
    if (v < 0) return false;
    value = (value << 4U) | static_cast<std::uint64_t>(v);
  }
  return true;
}

}  // namespace

std::string format_candump_line(std::uint64_t time_us, const std::string& iface,
                                const hal::CanFrame& frame) {
  char head[64];
  std::snprintf(head, sizeof head, "(%010llu.%06llu) ",
                static_cast<unsigned long long>(time_us / 1000000U),
                static_cast<unsigned long long>(time_us % 1000000U));
  std::string line = head + iface + ' ';
  char id[16];
  std::snprintf(id, sizeof id, frame.extended ? "%08X" : "%03X", static_cast<unsigned>(frame.id));
  line += id;
  if (frame.fd) {
    line += "##";
    line += "0123456789ABCDEF"[frame.brs ? kFlagBrs : 0U];
  } else {
    line += '#';
  }
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::uint8_t i = 0; i < frame.len; ++i) {
    line += kHex[frame.data[i] >> 4U];
    line += kHex[frame.data[i] & 0x0FU];
  }
  return line;
}

std::string parse_candump_line(const std::string& line, LoggedFrame& out) {
  unsigned long long sec = 0, usec = 0;
  char iface[32] = {0}, body[300] = {0};
  int consumed = 0;
  if (std::sscanf(line.c_str(), "(%llu.%llu) %31s %299s%n", &sec, &usec, iface, body, &consumed) !=
      4) {
    return "expected '(SEC.USEC) IFACE ID#DATA'";
  }
  const std::size_t dot = line.find('.');
  const std::size_t close = line.find(')');
  if (close == std::string::npos || close - dot - 1 != 6) return "expected 6 fractional digits";
  out = LoggedFrame{};
  out.time_us = sec * 1000000ULL + usec;
  out.iface = iface;
  const std::string frame(body);
  const std::size_t hash = frame.find('#');
  if (hash == std::string::npos) return "frame '" + frame + "' has no '#'";
  const std::string id_text = frame.substr(0, hash);
  std::uint64_t id = 0;
  if (!parse_hex(id_text, id) || (id_text.size() != 3 && id_text.size() != 8)) {
    return "id '" + id_text + "' must be 3 (standard) or 8 (extended) hex digits";
  }
  hal::CanFrame& f = out.frame;
  f.extended = id_text.size() == 8;
  if (f.extended && (id & kErrorFlag) != 0U) return "error frames are not supported";
  f.id = static_cast<std::uint32_t>(id);
  std::size_t pos = hash + 1;
  if (pos < frame.size() && frame[pos] == '#') {
    f.fd = true;
    if (pos + 1 >= frame.size()) return "CAN FD frame lacks its flags nibble";
    const int flags = hex_value(frame[pos + 1]);
    if (flags < 0) return "bad CAN FD flags nibble";
    f.brs = (static_cast<unsigned>(flags) & kFlagBrs) != 0U;
    pos += 2;
  } else if (pos < frame.size() && (frame[pos] == 'R' || frame[pos] == 'r')) {
    return "remote frames are not supported";
  }
  const std::string data = frame.substr(pos);
  if (data.size() % 2 != 0) return "data '" + data + "' has an odd number of hex digits";
  const std::size_t len = data.size() / 2;
  if (!hal::frame_len_is_valid(static_cast<std::uint8_t>(len > 255 ? 255 : len), f.fd)) {
    return "payload of " + std::to_string(len) + " bytes is not a valid " +
           (f.fd ? "CAN FD" : "classic CAN") + " length";
  }
  f.len = static_cast<std::uint8_t>(len);
  for (std::size_t i = 0; i < len; ++i) {
    const int hi = hex_value(data[2 * i]);
    const int lo = hex_value(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return "data '" + data + "' is not hex";
    f.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  f.timestamp_us = out.time_us;
  return {};
}

bool read_candump_log(std::istream& in, const std::string& file_name, std::vector<LoggedFrame>& out,
                      std::string& error) {
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] != '(') continue;  // canplayer treats these as comments
    LoggedFrame f;
    const std::string what = parse_candump_line(line, f);
    if (!what.empty()) {
      error = file_name + ":" + std::to_string(number) + ": " + what;
      return false;
    }
    out.push_back(f);
  }
  return true;
}

}  // namespace sftc::sil
