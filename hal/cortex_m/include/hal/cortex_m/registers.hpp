#pragma once
// The few Cortex-M system registers (ARMv7-M ARM, B3.2 and B3.3) the port uses.
#include <cstdint>

namespace sftc::hal::cortex_m::reg {

inline volatile std::uint32_t& at(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

constexpr std::uintptr_t kSysTickCsr = 0xE000E010U;  ///< control and status
constexpr std::uintptr_t kSysTickRvr = 0xE000E014U;  ///< reload value
constexpr std::uintptr_t kSysTickCvr = 0xE000E018U;  ///< current value (counts down)
constexpr std::uintptr_t kCpacr = 0xE000ED88U;       ///< coprocessor access (FPU enable)
constexpr std::uintptr_t kIcsr = 0xE000ED04U;        ///< interrupt control and state

constexpr std::uint32_t kCsrEnable = 1U << 0U;
constexpr std::uint32_t kCsrTickInt = 1U << 1U;
constexpr std::uint32_t kCsrCoreClock = 1U << 2U;
constexpr std::uint32_t kIcsrPendStSet = 1U << 26U;  ///< SysTick exception pending

}  // namespace sftc::hal::cortex_m::reg
