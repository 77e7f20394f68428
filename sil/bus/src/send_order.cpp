#include "bus/send_order.hpp"

#include <algorithm>
#include <limits>

namespace sftc::sil {

void SendOrder::add(const hal::CanFrame& frame) {
  Held h{frame, arrivals_++};
  if (h.frame.timestamp_us < last_written_us_) {
    h.frame.timestamp_us = last_written_us_;
    ++late_;
  }
  held_.push_back(h);
  std::push_heap(held_.begin(), held_.end(), sent_later);
}

void SendOrder::release_until(std::uint64_t until_us,
                              const std::function<void(const hal::CanFrame&)>& out) {
  while (!held_.empty() && held_.front().frame.timestamp_us <= until_us) {
    std::pop_heap(held_.begin(), held_.end(), sent_later);
    const hal::CanFrame f = held_.back().frame;
    held_.pop_back();
    last_written_us_ = f.timestamp_us;
    out(f);
  }
}

void SendOrder::release(std::uint64_t now_us,
                        const std::function<void(const hal::CanFrame&)>& out) {
  if (now_us >= window_us_) release_until(now_us - window_us_, out);
}

void SendOrder::release_all(const std::function<void(const hal::CanFrame&)>& out) {
  release_until(std::numeric_limits<std::uint64_t>::max(), out);
}

}  // namespace sftc::sil
