#include "bus/fault_injection.hpp"

#include <cstdlib>
#include <limits>

#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"
#include "protocol/signal.hpp"
#include "protocol/suspension_dbc.hpp"

namespace sftc::sil {
namespace {

const protocol::FrameDescriptor* descriptor_by_name(const std::string& name) {
  const std::pair<const char*, const protocol::FrameDescriptor*> aliases[] = {
      {"sensors", &protocol::dbc::kSensors},
      {"sync", &protocol::dbc::kSync},
      {"command", &protocol::dbc::kValveCommand},
      {"status", &protocol::dbc::kEcuStatus}};
  for (const auto& [alias, d] : aliases) {
    if (name == alias || name == d->name) return d;
  }
  return nullptr;
}

const protocol::FrameDescriptor* descriptor_by_id(std::uint32_t can_id) {
  for (const auto& d : protocol::dbc::kFrames) {
    if (d.can_id == can_id) return &d;
  }
  return nullptr;
}

bool parse_index(const std::string& s, std::uint64_t& out) {
  if (s == "end") {
    out = std::numeric_limits<std::uint64_t>::max();
    return true;
  }
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::strtoull(s.c_str(), nullptr, 10);
  return true;
}

/// Writes the first signal after the E2E header (SENSORS pressure_fr, VALVE_CMD spool_fr) as the
/// largest raw value its bit field holds, past the DBC maximum, and re-protects the frame, so
/// only the receiver's range check can catch it (the codec's encoder clamps to the DBC range).
bool push_out_of_range(hal::CanFrame& f) {
  const bool is_sensors = f.id == protocol::dbc::kSensors.can_id;
  if (!is_sensors && f.id != protocol::dbc::kValveCommand.can_id) return false;
  const protocol::FrameDescriptor* d =
      is_sensors ? &protocol::dbc::kSensors : &protocol::dbc::kValveCommand;
  const std::size_t index = is_sensors ? protocol::dbc::sensor_signal::kPressureFr
                                       : protocol::dbc::command_signal::kSpoolFr;
  const protocol::SignalDescriptor& signal = d->signals[index];
  const std::uint8_t field_bits =
      static_cast<std::uint8_t>(signal.length_bits - (signal.is_signed ? 1U : 0U));
  const auto field_max = static_cast<std::int64_t>((std::uint64_t{1} << field_bits) - 1U);
  if (!protocol::write_raw(signal, field_max, f.data.data(), f.len)) return false;
  const std::uint8_t alive = protocol::e2e_alive_counter(f.data.data(), f.len);
  return protocol::e2e_protect(d->data_id, alive, f.data.data(), f.len);
}

}  // namespace

std::optional<FaultRule> parse_fault_rule(const std::string& text, std::string& error) {
  const std::string form =
      "KIND:MESSAGE@FIRST[-LAST] (KIND drop|crc|repeat|jump|range|delay; MESSAGE "
      "sensors|sync|command|status or a DBC name; LAST a frame index or end)";
  const auto colon = text.find(':');
  const auto at = text.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) {
    error = "'" + text + "': expected " + form;
    return std::nullopt;
  }
  const std::string kind = text.substr(0, colon), message = text.substr(colon + 1, at - colon - 1);
  const std::string range = text.substr(at + 1);
  FaultRule rule;
  const std::pair<const char*, FaultKind> kinds[] = {
      {"drop", FaultKind::kDrop}, {"crc", FaultKind::kCrc},     {"repeat", FaultKind::kRepeat},
      {"jump", FaultKind::kJump}, {"range", FaultKind::kRange}, {"delay", FaultKind::kDelay}};
  bool known = false;
  for (const auto& [name, k] : kinds) {
    if (kind == name) rule.kind = k, known = true;
  }
  if (!known) {
    error = "'" + text + "': unknown fault kind '" + kind +
            "'; expected drop, crc, repeat, jump, range or delay";
    return std::nullopt;
  }
  const auto* d = descriptor_by_name(message);
  if (d == nullptr) {
    error = "'" + text + "': unknown message '" + message +
            "'; expected sensors, sync, command, status "
            "(or SENSORS, SYNC, VALVE_CMD, ECU_STATUS)";
    return std::nullopt;
  }
  if (rule.kind == FaultKind::kRange && d != &protocol::dbc::kSensors &&
      d != &protocol::dbc::kValveCommand) {
    error = "'" + text + "': range faults apply to sensors or command only";
    return std::nullopt;
  }
  rule.can_id = d->can_id;
  const auto dash = range.find('-');
  const std::string first = range.substr(0, dash),
                    last = dash == std::string::npos ? first : range.substr(dash + 1);
  if (!parse_index(first, rule.first) || first == "end" || !parse_index(last, rule.last) ||
      rule.last < rule.first) {
    error = "'" + text + "': bad frame range '" + range +
            "'; expected FIRST or FIRST-LAST with FIRST <= LAST";
    return std::nullopt;
  }
  return rule;
}

FaultInjector::FaultInjector(std::vector<FaultRule> rules) : rules_(std::move(rules)) {}

FaultInjector::Stream& FaultInjector::stream(std::uint32_t can_id) {
  for (auto& s : streams_) {
    if (s.can_id == can_id) return s;
  }
  streams_.push_back(Stream{});
  streams_.back().can_id = can_id;
  return streams_.back();
}

void FaultInjector::process(const hal::CanFrame& in, std::vector<hal::CanFrame>& out) {
  Stream& s = stream(in.id);
  const std::uint64_t n = s.count++;
  hal::CanFrame f = in;
  bool forward = true, hold = false;
  for (const FaultRule& r : rules_) {
    if (r.can_id != in.id || n < r.first || n > r.last) continue;
    ++injected_;
    switch (r.kind) {
      case FaultKind::kDrop:
        forward = false;
        break;
      case FaultKind::kCrc:
        if (f.len >= protocol::kE2eMinFrameBytes)
          f.data[f.len - 1U] ^= 0x01U;  // the CRC no longer matches
        break;
      case FaultKind::kRepeat:
        if (s.has_previous) f = s.previous;
        break;
      case FaultKind::kJump: {
        const auto* d = descriptor_by_id(in.id);
        const std::uint8_t alive = protocol::e2e_alive_counter(f.data.data(), f.len);
        if (d != nullptr)
          protocol::e2e_protect(d->data_id, static_cast<std::uint8_t>(alive + 5U), f.data.data(),
                                f.len);
        break;
      }
      case FaultKind::kRange:
        push_out_of_range(f);
        break;
      case FaultKind::kDelay:
        hold = true;
        break;
    }
  }
  if (forward && !hold) {  // what the receiver last saw from the sender, to send again on "repeat"
    s.previous = f;
    s.has_previous = true;
  }
  const bool release = s.has_delayed;
  const hal::CanFrame delayed = s.delayed;
  s.has_delayed = false;
  if (hold) {
    s.delayed = f;
    s.has_delayed = true;
  } else if (forward) {
    out.push_back(f);
  }
  if (release) out.push_back(delayed);
}

}  // namespace sftc::sil
