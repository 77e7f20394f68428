#include "hal/cortex_m/systick.hpp"

#include "hal/cortex_m/registers.hpp"

namespace sftc::hal::cortex_m {
namespace {
volatile std::uint32_t g_periods = 0;
}  // namespace

extern "C" void SysTick_Handler() {
  g_periods = g_periods + 1U;
}

std::uint32_t SysTick::periods() {
  return g_periods;
}

SysTick::SysTick(std::uint32_t period_us)
    : reload_(static_cast<std::uint32_t>(std::uint64_t{kCoreClockHz} * period_us / 1000000U) - 1U),
      period_us_(period_us) {
  reg::at(reg::kSysTickCsr) = 0;
  reg::at(reg::kSysTickRvr) = reload_;
  reg::at(reg::kSysTickCvr) = 0;
  g_periods = 0;
  reg::at(reg::kSysTickCsr) = reg::kCsrEnable | reg::kCsrTickInt | reg::kCsrCoreClock;
}

std::uint32_t SysTick::wait_next() {
  while (g_periods == seen_) asm volatile("wfi" ::: "memory");
  const std::uint32_t now = g_periods;
  const std::uint32_t missed = now - seen_ - 1U;
  seen_ = now;
  return missed;
}

std::uint64_t SysTick::core_clocks() const {
  for (;;) {
    std::uint32_t periods = g_periods;
    const std::uint32_t value = reg::at(reg::kSysTickCvr);
    const bool pending = (reg::at(reg::kIcsr) & reg::kIcsrPendStSet) != 0U;
    if (periods != g_periods) continue;  // the interrupt ran in between: read again
    // Reloaded but the interrupt not yet taken: the period count is one behind the counter.
    if (pending && value > reload_ / 2U) ++periods;
    return std::uint64_t{periods} * (reload_ + 1U) + (reload_ - value);
  }
}

std::uint64_t SysTick::now_us() const {
  return core_clocks() * 1000000U / kCoreClockHz;
}

}  // namespace sftc::hal::cortex_m
