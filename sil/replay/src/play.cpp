#include "replay/play.hpp"

#include <sys/prctl.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "canlog/frame_source.hpp"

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

namespace {

/// build_schedule frame by frame: the offset of each frame and its bus, counting what is not sent.
class ScheduleBuilder {
 public:
  ScheduleBuilder(const PlayOptions& o, PlaySchedule& s, std::map<std::string, std::size_t>& index)
      : o_(o), s_(s), index_(index) {}
  std::size_t target_of(const std::string& bus) {
    const auto [it, added] = index_.emplace(bus, s_.buses.size());
    if (added) s_.buses.push_back(bus);
    return it->second;
  }
  /// true when f is to be sent: its offset and target in out.
  bool add(const sil::LoggedFrame& f, ScheduledFrame& out) {
    if (started_) {
      std::uint64_t gap = f.time_ns > prev_ns_ ? f.time_ns - prev_ns_ : 0;  // a step back: at once
      if (o_.skip_gaps_s) {
        const auto cap = static_cast<std::uint64_t>(std::llround(*o_.skip_gaps_s * 1e9));
        if (gap > cap) gap = cap;
      }
      offset_ += gap;
    }
    started_ = true;
    prev_ns_ = f.time_ns;
    if (!o_.filter.passes(f.frame)) {
      ++s_.filtered;
      return false;
    }
    if (f.frame.error || f.frame.rtr) {
      ++s_.not_sendable;
      return false;
    }
    const std::string* bus = nullptr;
    if (const auto it = o_.map.find(f.iface); it != o_.map.end()) {
      bus = &it->second;
    } else if (!o_.bus.empty()) {
      bus = &o_.bus;
    } else {
      ++s_.unmapped;
      ++s_.unmapped_ifaces[f.iface];
      return false;
    }
    out.offset_ns = offset_;
    out.target = target_of(*bus);
    return true;
  }
  /// One loop's length once every frame was added.
  std::uint64_t loop_length_ns() const {
    return offset_ + static_cast<std::uint64_t>(std::llround(o_.loop_gap_s * 1e9));
  }

 private:
  const PlayOptions& o_;
  PlaySchedule& s_;
  std::map<std::string, std::size_t>& index_;
  bool started_ = false;
  std::uint64_t prev_ns_ = 0, offset_ = 0;
};

}  // namespace

PlaySchedule build_schedule(const std::vector<sil::LoggedFrame>& log, const PlayOptions& o) {
  PlaySchedule s;
  std::map<std::string, std::size_t> bus_index;
  ScheduleBuilder builder(o, s, bus_index);
  for (std::size_t k = 0; k < log.size(); ++k) {
    ScheduledFrame sf;
    if (!builder.add(log[k], sf)) continue;
    sf.index = k;
    s.frames.push_back(sf);
  }
  s.loop_length_ns = builder.loop_length_ns();
  return s;
}

int play(const std::vector<sil::LoggedFrame>& log, const PlayOptions& o) {
  return play_stream(
      [&](std::string& /*error*/) {
        class VectorSource final : public sil::FrameSource {
         public:
          explicit VectorSource(const std::vector<sil::LoggedFrame>& frames)
              : FrameSource("<frames>", sil::LogFormat::kCandump), frames_(frames) {}
          bool next(sil::LoggedFrame& out) override {
            if (k_ == frames_.size()) return false;
            out = frames_[k_++];
            return true;
          }
          std::uint64_t offset() const override { return k_; }

         private:
          const std::vector<sil::LoggedFrame>& frames_;
          std::size_t k_ = 0;
        };
        return std::unique_ptr<sil::FrameSource>(std::make_unique<VectorSource>(log));
      },
      o);
}

int play_stream(const OpenLog& open, const PlayOptions& o) {
  // Every bus a frame may go to is opened first (the default and the --map targets), so no frame
  // waits for a port to open; the log is then read as it is played, once per loop.
  PlaySchedule schedule;
  std::map<std::string, std::size_t> bus_index;
  {
    ScheduleBuilder registrar(o, schedule, bus_index);
    if (!o.bus.empty()) registrar.target_of(o.bus);
    for (const auto& [iface, bus] : o.map) registrar.target_of(bus);
  }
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
  std::size_t sent = 0, refused = 0, loops_done = 0, scheduled = 0;
  constexpr std::uint64_t kLead_ns = 2000000;  // the first frame 2 ms after start: nothing is late
  const std::uint64_t start = monotonic_ns() + kLead_ns;
  const double per_ns = 1.0 / o.speed;
  std::string read_error;
  for (unsigned loop = 0; (o.loops == 0 || loop < o.loops) && g_stop == 0; ++loop) {
    std::string error;
    std::unique_ptr<sil::FrameSource> source = open(error);
    if (!source) {
      read_error = error;
      break;
    }
    // Loop 0 counts what is not sent; later loops count into a scratch schedule (same log).
    PlaySchedule scratch;
    std::map<std::string, std::size_t> scratch_index = bus_index;
    scratch.buses = schedule.buses;
    ScheduleBuilder builder(o, loop == 0 ? schedule : scratch,
                            loop == 0 ? bus_index : scratch_index);
    const double loop_base =
        static_cast<double>(loop) * static_cast<double>(schedule.loop_length_ns);
    sil::LoggedFrame f;
    ScheduledFrame sf;
    while (g_stop == 0 && source->next(f)) {
      if (!builder.add(f, sf)) continue;
      if (loop == 0) ++scheduled;
      const std::uint64_t due =
          start + static_cast<std::uint64_t>(
                      std::llround((loop_base + static_cast<double>(sf.offset_ns)) * per_ns));
      if (!hal::rt::sleep_until_ns(due, spin_ns, &g_stop)) break;
      // The send time is when the frame is handed to the bus (the write begins).
      timing.add((static_cast<double>(monotonic_ns()) - static_cast<double>(due)) * 1e-3);
      const hal::ErrorCode rc = ports[sf.target]->send(f.frame);
      if (rc == hal::ErrorCode::kOk)
        ++sent;
      else
        ++refused;
    }
    if (!source->error().empty()) {
      read_error = source->error();
      break;
    }
    if (loop == 0) schedule.loop_length_ns = builder.loop_length_ns();
    if (g_stop == 0) ++loops_done;
    if (scheduled == 0) break;  // nothing to send: no point in looping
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
  if (!read_error.empty()) {
    std::cerr << "sftc-replay: " << read_error << "\n";
    return 2;
  }
  if (scheduled == 0 && g_stop == 0) {  // an empty log is an input error, not a quiet success
    const bool empty = schedule.filtered + schedule.unmapped + schedule.not_sendable == 0;
    std::cerr << "sftc-replay play: nothing to send: "
              << (empty ? "the log holds no CAN frame" : "every frame was left out (see above)")
              << "\n";
    if (empty) return 2;
  }
  return refused > 0 ? 1 : 0;
}

}  // namespace sftc::replay
