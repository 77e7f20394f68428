#pragma once
// The SysTick timer as the fixed-step loop's tick and the app's clock (core clock source, one
// interrupt per period). The board's core clock comes from the build (SFTC_CORE_CLOCK_HZ: 25 MHz
// on qemu's mps2 boards). Under qemu -icount shift=0 every instruction advances virtual time by
// 1 ns, so one SysTick count is core_ns_per_tick instructions (40 at 25 MHz).
#include <cstddef>
#include <cstdint>

#include "hal/monotonic_clock.hpp"
#include "hal/periodic_tick.hpp"

namespace sftc::hal::cortex_m {

class SysTick final : public PeriodicTick, public MonotonicClock {
 public:
  static constexpr std::uint32_t kCoreClockHz = SFTC_CORE_CLOCK_HZ;

  /// Starts SysTick with one interrupt every period_us (≤ 2^24 core clocks).
  explicit SysTick(std::uint32_t period_us);

  /// Sleeps (wfi) until the next tick; returns the ticks missed since the last call.
  std::uint32_t wait_next() override;
  std::uint64_t now_us() const override;

  /// Core clocks since start, exact to the clock (period count + current counter, read
  /// consistently).
  std::uint64_t core_clocks() const;
  std::uint32_t reload() const { return reload_; }
  /// Periods elapsed (incremented by the SysTick interrupt).
  static std::uint32_t periods();

  // Never on a heap: keeps the virtual destructor off the global operator delete (and free).
  static void operator delete(void* /*p*/, std::size_t /*size*/) {}

 private:
  std::uint32_t reload_;
  std::uint32_t period_us_;
  std::uint32_t seen_ = 0;
};

/// The SysTick exception handler (in the vector table of startup.cpp).
extern "C" void SysTick_Handler();

}  // namespace sftc::hal::cortex_m
