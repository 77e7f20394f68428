#pragma once
// Instructions of a code region under qemu -icount shift=0, where virtual time advances 1 ns per
// instruction and SysTick counts the 25 MHz core clock: one count = 40 instructions. To get below
// that quantum the probe starts on a counter edge (spin until the count changes) and, after the
// region, spins to the next edge counting loop iterations (4 instructions each): region =
// 40·counts − 4·iterations − the probe's own fixed cost (calibrated on an empty region). The
// region must stay within one SysTick period (the caller checks SysTick::periods()).
#include <cstdint>

#include "hal/cortex_m/registers.hpp"
#include "hal/cortex_m/systick.hpp"

namespace sftc::target {

inline constexpr std::uint32_t kNsPerCoreClock = 1000000000U / hal::cortex_m::SysTick::kCoreClockHz;
inline constexpr std::uint32_t kSpinInstructions = 4;

/// Spins until the SysTick counter changes; returns {new counter value, iterations}.
struct Edge {
  std::uint32_t value;
  std::uint32_t spins;
};
[[gnu::always_inline]] inline Edge spin_to_edge() {
  std::uint32_t first = 0;
  std::uint32_t value = 0;
  std::uint32_t spins = 0;
  const std::uintptr_t cvr = hal::cortex_m::reg::kSysTickCvr;
  asm volatile(
      "ldr %[first], [%[cvr]]\n"
      "movs %[spins], #0\n"
      "1:\n"
      "ldr %[value], [%[cvr]]\n"
      "adds %[spins], %[spins], #1\n"
      "cmp %[value], %[first]\n"
      "beq 1b\n"
      : [first] "=&r"(first), [value] "=&r"(value), [spins] "=&r"(spins)
      : [cvr] "r"(cvr)
      : "cc", "memory");
  return {value, spins};
}

class InstructionProbe {
 public:
  template <typename F>
  std::int32_t measure(F&& region) {
    const Edge start = spin_to_edge();
    region();
    const Edge end = spin_to_edge();
    const std::uint32_t clocks = start.value - end.value;  // SysTick counts down
    return static_cast<std::int32_t>(clocks * kNsPerCoreClock) -
           static_cast<std::int32_t>(end.spins * kSpinInstructions) - overhead_;
  }
  /// The probe's own cost, so that an empty region reads 0 (mean of 32: the edges fall at
  /// different phases of the spin loop, each reading is within ±kSpinInstructions).
  void calibrate() {
    overhead_ = 0;
    std::int32_t sum = 0;
    constexpr std::int32_t kRuns = 32;
    for (std::int32_t i = 0; i < kRuns; ++i) sum += measure([] { asm volatile("" ::: "memory"); });
    overhead_ = (sum + kRuns / 2) / kRuns;
  }

 private:
  std::int32_t overhead_ = 0;
};

}  // namespace sftc::target
