#include "replay/play.hpp"

#include <sys/prctl.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "hal/linux/bus_factory.hpp"
#include "hal/linux/realtime.hpp"

namespace sftc::replay {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*signal*/) {
  g_stop = 1;
}

using hal::rt::monotonic_ns;

bool parse_u32(std::string_view s, std::uint32_t& v) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2);
  if (s.empty() || s.size() > 8) return false;
  v = 0;
  for (char c : s) {
    int d = -1;
    if (c >= '0' && c <= '9')
      d = c - '0';
    else if (c >= 'A' && c <= 'F')
      d = c - 'A' + 10;
    else if (c >= 'a' && c <= 'f')
      d = c - 'a' + 10;
    if (d < 0) return false;
    v = (v << 4U) | static_cast<std::uint32_t>(d);
  }
  return true;
}

}  // namespace

std::string parse_id_list(std::string_view text, std::vector<IdMatch>& out) {
  if (text.empty()) return "empty id list";
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string_view item = text.substr(pos, comma - pos);
    const std::size_t colon = item.find(':');
    IdMatch m;
    if (!parse_u32(item.substr(0, colon), m.id) ||
        (colon != std::string_view::npos && !parse_u32(item.substr(colon + 1), m.mask))) {
      return "'" + std::string(item) + "' is not a hex id or ID:MASK (e.g. 100, 0x110, 100:7F0)";
    }
    out.push_back(m);
    pos = comma + 1;
  }
  return {};
}

bool IdFilter::passes(const hal::CanFrame& frame) const {
  const auto hit = [&](const std::vector<IdMatch>& list) {
    for (const auto& m : list) {
      if ((frame.id & m.mask) == (m.id & m.mask)) return true;
    }
    return false;
  };
  if (!include.empty() && !hit(include)) return false;
  return !hit(exclude);
}

PlaySchedule build_schedule(const std::vector<sil::LoggedFrame>& log, const PlayOptions& o) {
  PlaySchedule s;
  std::map<std::string, std::size_t> bus_index;
  const auto target_of = [&](const std::string& bus) {
    const auto [it, added] = bus_index.emplace(bus, s.buses.size());
    if (added) s.buses.push_back(bus);
    return it->second;
  };
  std::uint64_t offset = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (k > 0) {
      const std::uint64_t a = log[k - 1].time_ns, b = log[k].time_ns;
      std::uint64_t gap = b > a ? b - a : 0;  // a step back in the log is played at once
      if (o.skip_gaps_s) {
        const auto cap = static_cast<std::uint64_t>(std::llround(*o.skip_gaps_s * 1e9));
        if (gap > cap) gap = cap;
      }
      offset += gap;
    }
    const sil::LoggedFrame& f = log[k];
    if (!o.filter.passes(f.frame)) {
      ++s.filtered;
      continue;
    }
    if (f.frame.error || f.frame.rtr) {
      ++s.not_sendable;
      continue;
    }
    std::string bus;
    if (const auto it = o.map.find(f.iface); it != o.map.end()) {
      bus = it->second;
    } else if (!o.bus.empty()) {
      bus = o.bus;
    } else {
      ++s.unmapped;
      ++s.unmapped_ifaces[f.iface];
      continue;
    }
    s.frames.push_back({offset, k, target_of(bus)});
  }
  s.loop_length_ns = offset + static_cast<std::uint64_t>(std::llround(o.loop_gap_s * 1e9));
  return s;
}

int play(const std::vector<sil::LoggedFrame>& log, const PlayOptions& o) {
  const PlaySchedule schedule = build_schedule(log, o);
  std::vector<std::unique_ptr<hal::CanPort>> ports;
  for (const auto& b : schedule.buses) {
    std::string error;
    const auto arg = hal::parse_bus_argument(b, error);
    if (!arg || arg->kind == hal::BusKind::kInProcess) {
      std::cerr << "sftc-replay play: bus " << b << ": "
                << (arg ? "inproc has no other process to play to" : error) << "\n";
      return 2;
    }
    auto port = hal::open_bus_port(*arg, {}, error);
    if (!port) {
      std::cerr << "sftc-replay play: bus " << b << ": " << error << "\n";
      return 2;
    }
    ports.push_back(std::move(port));
  }
  // The kernel rounds timer wake-ups up by the thread's slack (50 us by default): ask for none.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (o.realtime) hal::rt::enter_realtime("sftc-replay play", 50);
  const auto spin_ns = static_cast<std::uint64_t>(std::llround(o.spin_s * 1e9));

  hal::rt::TimingStats timing(1.0, 1e6);  // 1 us bins up to 1 s
  std::size_t sent = 0, refused = 0, loops_done = 0;
  constexpr std::uint64_t kLead_ns = 2000000;  // the first frame 2 ms after start: nothing is late
  const std::uint64_t start = monotonic_ns() + kLead_ns;
  const double per_ns = 1.0 / o.speed;
  for (unsigned loop = 0;
       (o.loops == 0 || loop < o.loops) && g_stop == 0 && !schedule.frames.empty(); ++loop) {
    const double loop_base =
        static_cast<double>(loop) * static_cast<double>(schedule.loop_length_ns);
    for (const auto& sf : schedule.frames) {
      if (g_stop != 0) break;
      const std::uint64_t due =
          start + static_cast<std::uint64_t>(
                      std::llround((loop_base + static_cast<double>(sf.offset_ns)) * per_ns));
      if (!hal::rt::sleep_until_ns(due, spin_ns, &g_stop)) break;
      // The send time is when the frame is handed to the bus (the write begins).
      timing.add((static_cast<double>(monotonic_ns()) - static_cast<double>(due)) * 1e-3);
      const hal::ErrorCode rc = ports[sf.target]->send(log[sf.index].frame);
      if (rc == hal::ErrorCode::kOk)
        ++sent;
      else
        ++refused;
    }
    if (g_stop == 0) ++loops_done;
  }
  const double wall_s = static_cast<double>(monotonic_ns() - start) * 1e-9;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  char line[512];
  std::snprintf(line, sizeof line,
                "sftc-replay play: %zu frames sent, %zu loop%s in %.3f s; timing error vs schedule "
                "(1 us bins): "
                "median %.0f us, p99 %.0f us, max %.0f us",
                sent, loops_done, loops_done == 1 ? "" : "s", wall_s, timing.percentile(50),
                timing.percentile(99), timing.max());
  std::cout << line;
  std::string skipped;
  const auto add = [&](std::size_t n, const std::string& what) {
    if (n == 0) return;
    skipped += (skipped.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(schedule.filtered, "filtered by id");
  std::string ifaces;
  for (const auto& [name, n] : schedule.unmapped_ifaces)
    ifaces += (ifaces.empty() ? "" : " ") + name;
  add(schedule.unmapped, "of unmapped interfaces (" + ifaces + ")");
  add(schedule.not_sendable, "error/remote frames (no bus port sends them)");
  if (!skipped.empty()) std::cout << "; not sent per loop: " << skipped;
  if (refused > 0) std::cout << "; " << refused << " refused by the bus";
  if (g_stop != 0) std::cout << "; interrupted";
  std::cout << "\n";
  return refused > 0 ? 1 : 0;
}

}  // namespace sftc::replay
