#pragma once
// The bus recorder's frames in the order they were sent. On a session bus a sender hands its
// frames to the peer waiting for them before the recorder's copy, so an answer can reach the
// recorder before what it answers; each frame carries its send time (UdpCanPort's
// stamp_send_time), so the recorder holds frames for a window and writes them oldest first:
// bus.log lists an answer after what it answers, and its times never go back.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "hal/can_frame.hpp"

namespace sftc::sil {

class SendOrder {
 public:
  /// Frames are held until `window_us` after their send time: far longer than a datagram takes
  /// from its sender's stamp to the recorder's socket.
  explicit SendOrder(std::uint64_t window_us) : window_us_(window_us) {}
  /// A received frame, stamped with its send time (or, without one, its receive time).
  void add(const hal::CanFrame& frame);
  /// Hands `out` every held frame sent at or before now_us − window, oldest first (frames of one
  /// send time in the order they came).
  void release(std::uint64_t now_us, const std::function<void(const hal::CanFrame&)>& out);
  /// Hands `out` every held frame, oldest first (the run is over).
  void release_all(const std::function<void(const hal::CanFrame&)>& out);
  /// Frames that came after a frame sent later had been written (their stamp older than the
  /// window allows): written with that frame's time, so the log's times still never go back.
  std::uint64_t late() const { return late_; }
  std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    hal::CanFrame frame;
    std::uint64_t arrival;  ///< order among frames of one send time
  };
  /// The heap's order (std::push_heap keeps the largest first): the oldest comes out first.
  static bool sent_later(const Held& a, const Held& b) {
    return a.frame.timestamp_us != b.frame.timestamp_us
               ? a.frame.timestamp_us > b.frame.timestamp_us
               : a.arrival > b.arrival;
  }
  void release_until(std::uint64_t until_us, const std::function<void(const hal::CanFrame&)>& out);
  std::uint64_t window_us_;
  std::vector<Held> held_;  ///< a min-heap on (timestamp, arrival)
  std::uint64_t arrivals_ = 0, last_written_us_ = 0, late_ = 0;
};

}  // namespace sftc::sil
