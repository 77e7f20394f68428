#pragma once
// Shared by the log-parser fuzz targets: a parsed frame, written as candump and read back, must be
// the same frame (the writer and the reader agree on everything the reader accepts).
#include <cstdlib>

#include "canlog/candump_log.hpp"

namespace sftc::fuzz {

inline void require(bool ok) {
  if (!ok) std::abort();  // libFuzzer reports the input as a crash
}

inline void require_candump_round_trip(const sil::LoggedFrame& f) {
  const std::string line = sil::format_candump_line(f);
  sil::LoggedFrame back;
  require(sil::parse_candump_line(line, back).empty());
  require(back.time_ns == f.time_ns && back.iface == f.iface && back.direction == f.direction);
  const hal::CanFrame& a = f.frame;
  const hal::CanFrame& b = back.frame;
  require(a.id == b.id && a.extended == b.extended && a.fd == b.fd && a.brs == b.brs &&
          a.esi == b.esi && a.rtr == b.rtr && a.error == b.error && a.len == b.len &&
          a.timestamp_us == b.timestamp_us);
  for (std::uint8_t i = 0; i < a.len && !a.rtr; ++i) require(a.data[i] == b.data[i]);
}

}  // namespace sftc::fuzz
