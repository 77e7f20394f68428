#pragma once
// VALVE_CMD payload against the host's: byte-equal, or how many spool LSBs (the DBC's 5 µm
// resolution) the decoded commands differ by.
#include <cstdint>
#include <cstring>

#include "hal/can_frame.hpp"
#include "protocol/messages.hpp"

namespace sftc::target {

inline constexpr float kSpoolLsb_m = 5e-6F;  // DBC VLV_SpoolCmd_* scale

struct ValveMatch {
  bool exact = false;
  bool within_one_lsb = false;
  std::uint32_t max_lsb = 0;
};

inline ValveMatch compare_valve(const hal::CanFrame& frame, const std::uint8_t* host_payload) {
  ValveMatch m;
  const std::size_t len = protocol::dbc::kValveCommand.length_bytes;
  m.exact = frame.len == len && std::memcmp(frame.data.data(), host_payload, len) == 0;
  protocol::ValveCommandFrame a;
  protocol::ValveCommandFrame b;
  std::uint8_t alive_a = 0;
  std::uint8_t alive_b = 0;
  if (protocol::decode(frame.data.data(), frame.len, a, alive_a) != protocol::CodecStatus::kOk ||
      protocol::decode(host_payload, len, b, alive_b) != protocol::CodecStatus::kOk ||
      alive_a != alive_b) {
    m.max_lsb = 0xFFFFFFFFU;
    return m;
  }
  for (std::size_t i = 0; i < a.spool_cmd_m.size(); ++i) {
    const float d = a.spool_cmd_m[i] > b.spool_cmd_m[i] ? a.spool_cmd_m[i] - b.spool_cmd_m[i]
                                                        : b.spool_cmd_m[i] - a.spool_cmd_m[i];
    const auto lsb = static_cast<std::uint32_t>(d / kSpoolLsb_m + 0.5F);
    if (lsb > m.max_lsb) m.max_lsb = lsb;
  }
  m.within_one_lsb = m.max_lsb <= 1U;
  return m;
}

}  // namespace sftc::target
