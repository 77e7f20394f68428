#include "plant/road_samples.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <utility>

#include <sys/mman.h>

namespace sftc::plant {
namespace {
constexpr std::size_t kHugePage_bytes = std::size_t{2} << 20U;
constexpr std::size_t kDoublesPerStep = 8;
constexpr std::uint8_t kEmpty = 0, kWriting = 1, kReady = 2;

/// Memory for `doubles`, in whole huge pages (aligned to one) and advised as such.
double* allocate_heights(std::size_t doubles) {
  const std::size_t bytes = doubles * sizeof(double);
  const std::size_t whole = (bytes + kHugePage_bytes - 1) / kHugePage_bytes * kHugePage_bytes;
  void* p = std::aligned_alloc(kHugePage_bytes, whole);
  if (p == nullptr) throw std::bad_alloc();
  (void)madvise(p, whole, MADV_HUGEPAGE);  // a hint: without it, 4 KiB pages
  return static_cast<double*>(p);
}
}  // namespace

void RoadSamples::Free::operator()(double* p) const {
  std::free(p);  // NOLINT(cppcoreguidelines-no-malloc): aligned_alloc's memory
}

RoadSamples::RoadSamples() : road_(RoadOptions{}) {}

RoadSamples::RoadSamples(const RoadOptions& options, double step_s, std::int64_t steps)
    : RoadSamples() {
  assign(options, step_s, steps);
}

void RoadSamples::start(const RoadOptions& options, double step_s, std::int64_t steps) {
  if (!(step_s > 0.0 && std::isfinite(step_s))) {
    throw std::invalid_argument("road samples: the step must be > 0 s");
  }
  Road road(options);  // these two may throw: then the samples stay as they were
  const std::int64_t n_max = std::clamp<std::int64_t>(steps, 0, kMaxSteps);
  assigned_ = false;  // from here on the memory may change, even if an allocation throws
  if (n_max > capacity_) {
    heights_.reset(allocate_heights(static_cast<std::size_t>(n_max) * kDoublesPerStep));
    state_ = std::make_unique<std::atomic<std::uint8_t>[]>(static_cast<std::size_t>(n_max));
    capacity_ = n_max;
  }
  road_ = std::move(road);
  step_s_ = step_s;
  steps_ = n_max;
  for (std::int64_t n = 0; n < n_max; ++n) state_[n].store(kEmpty, std::memory_order_relaxed);
}

bool RoadSamples::assign(const RoadOptions& options, double step_s, std::int64_t steps) {
  const bool same_steps =
      assigned_ && step_s == step_s_ && std::clamp<std::int64_t>(steps, 0, kMaxSteps) == steps_;
  if (same_steps && same_road(road_.options(), options)) {
    return false;  // the same calls on the same arguments would give the same heights
  }
  if (same_steps && same_front_axle(road_.options(), options)) {
    road_ = Road(options);  // another wheelbase: only the rear axle's heights change
    for (std::int64_t n = 0; n < steps_; ++n) {
      // heights()'s rear at the times below: the same doubles.
      const double t = static_cast<double>(n) * step_s_;
      const double delay_s = road_.options().rear_delay_s;
      double* at = heights_.get() + static_cast<std::size_t>(n) * kDoublesPerStep;
      Eigen::Map<Eigen::Vector2d>(at + 2) = road_.axle_m((t + 0.5 * step_s_) - delay_s);
      Eigen::Map<Eigen::Vector2d>(at + 6) = road_.axle_m((t + step_s_) - delay_s);
    }
    return true;
  }
  start(options, step_s, steps);
  for (std::int64_t n = 0; n < steps_; ++n) {
    // Plant::step's expressions, t = n·h then t + 0.5·h and t + h: the same doubles.
    const double t = static_cast<double>(n) * step_s_;
    put(n, road_.heights(t + 0.5 * step_s_), road_.heights(t + step_s_));
  }
  assigned_ = true;
  return true;
}

bool RoadSamples::get(std::int64_t n, Eigen::Vector4d& half_m, Eigen::Vector4d& end_m) const {
  // Acquire: the heights written before the kReady release are visible.
  if (n >= steps_ || state_[n].load(std::memory_order_acquire) != kReady) return false;
  const double* at = heights_.get() + static_cast<std::size_t>(n) * kDoublesPerStep;
  half_m = Eigen::Map<const Eigen::Vector4d>(at);
  end_m = Eigen::Map<const Eigen::Vector4d>(at + 4);
  return true;
}

void RoadSamples::put(std::int64_t n, const Eigen::Vector4d& half_m, const Eigen::Vector4d& end_m) {
  if (n >= steps_) return;
  // One writer per step: the plant that moves it from kEmpty to kWriting.
  std::uint8_t expected = kEmpty;
  if (!state_[n].compare_exchange_strong(expected, kWriting, std::memory_order_relaxed)) return;
  double* at = heights_.get() + static_cast<std::size_t>(n) * kDoublesPerStep;
  Eigen::Map<Eigen::Vector4d> half_at(at), end_at(at + 4);
  half_at = half_m;
  end_at = end_m;
  state_[n].store(kReady, std::memory_order_release);
}

}  // namespace sftc::plant
