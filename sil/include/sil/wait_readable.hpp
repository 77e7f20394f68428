#pragma once
// Wait for a lockstep peer's frame: spin briefly (the answer usually comes within microseconds, and
// a blocking poll costs a scheduler round trip per frame), then block up to the timeout.
#include <poll.h>

#include <chrono>

namespace sftc::sil {

inline bool wait_readable(pollfd& pfd, int timeout_ms) {
  constexpr auto kSpin = std::chrono::microseconds(500);
  const auto until = std::chrono::steady_clock::now() + kSpin;
  do {
    if (poll(&pfd, 1, 0) > 0) return true;
  } while (std::chrono::steady_clock::now() < until);
  return poll(&pfd, 1, timeout_ms) > 0;
}

}  // namespace sftc::sil
