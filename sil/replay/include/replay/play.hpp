#pragma once
// sftc-replay play: canplayer-like playback of a log onto buses (SocketCAN interfaces or the
// loopback transport). Frame k of loop l is due at
//   start + (offset(k) + l · loop_length) / speed
// where offset(k) is its log time since the log's first frame less the gaps cut by --skip-gaps,
// and start is one clock reading taken before the first frame: every frame is scheduled on that
// absolute time (clock_nanosleep TIMER_ABSTIME, CLOCK_MONOTONIC), so lateness never accumulates.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "canlog/candump_log.hpp"
#include "canlog/frame_source.hpp"
#include "hal/can_frame.hpp"

namespace sftc::replay {

/// "100", "0x100", "1ABCDEF0", or "ID:MASK" (matches when (id & MASK) == (ID & MASK)), as
/// candump's filters; a list is comma-separated.
struct IdMatch {
  std::uint32_t id = 0;
  std::uint32_t mask = 0xFFFFFFFFU;
};
/// Appends the matches of `text`; empty string on success, else what is wrong.
std::string parse_id_list(std::string_view text, std::vector<IdMatch>& out);

struct IdFilter {
  std::vector<IdMatch> include;  ///< empty = every id
  std::vector<IdMatch> exclude;
  bool passes(const hal::CanFrame& frame) const;
};

struct PlayOptions {
  std::string bus;                         ///< default target ("" = only mapped interfaces)
  std::map<std::string, std::string> map;  ///< log interface -> bus argument
  double speed = 1.0;                      ///< > 0; 2 = twice as fast
  unsigned loops = 1;                      ///< 0 = until interrupted
  std::optional<double> skip_gaps_s;       ///< gaps longer than this are cut to it [s]
  double loop_gap_s = 0.0;                 ///< pause between loops [s of log time]
  IdFilter filter;
  double spin_s = 0.0;    ///< wake this early and busy-wait the rest (hides wake-up latency)
  bool realtime = false;  ///< SCHED_FIFO (priority 50) and locked memory, when permitted
};

struct ScheduledFrame {
  std::uint64_t offset_ns = 0;  ///< log time since the first frame, gaps cut, before speed
  std::size_t index = 0;        ///< into the log
  std::size_t target = 0;       ///< into PlaySchedule::buses
};

struct PlaySchedule {
  std::vector<std::string> buses;  ///< distinct bus arguments to open
  std::vector<ScheduledFrame> frames;
  std::uint64_t loop_length_ns = 0;                          ///< one loop's span plus the loop gap
  std::size_t filtered = 0, unmapped = 0, not_sendable = 0;  ///< per loop
  std::map<std::string, std::size_t> unmapped_ifaces;
};

/// Pure: which frames go where and when (one loop).
PlaySchedule build_schedule(const std::vector<sil::LoggedFrame>& log, const PlayOptions& options);

/// Plays the log; prints the summary line to stdout. Exit status: 0 ok, 1 a bus refused frames,
/// 2 usage, bus or log error.
int play(const std::vector<sil::LoggedFrame>& log, const PlayOptions& options);

/// Opens the log once per loop (nullptr and error when it cannot).
using OpenLog = std::function<std::unique_ptr<sil::FrameSource>(std::string& error)>;
/// The same, streaming: the log is read as it is played and re-opened for each loop, so memory
/// stays flat whatever its length (the loop length is known after the first loop). Every bus a
/// frame may go to (--bus and the --map targets) is opened before the first frame.
int play_stream(const OpenLog& open, const PlayOptions& options);

}  // namespace sftc::replay
