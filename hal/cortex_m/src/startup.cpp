// Reset handler and vector table of the Cortex-M images (no crt0: newlib's rdimon crt0 faults
// under qemu and would bring its heap). FPU on, .data copied, .bss cleared, static constructors
// run, sftc_image_main() called, its result reported through semihosting.
#include <cstddef>
#include <cstdint>

#include "hal/cortex_m/semihosting.hpp"
#include "hal/cortex_m/systick.hpp"

extern "C" {
// Linker script symbols (linker/mps2.ld).
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern const std::uint32_t __data_load[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern std::uint32_t __stack_top[];
using InitFn = void (*)();
extern const InitFn __preinit_array_start[];
extern const InitFn __preinit_array_end[];
extern const InitFn __init_array_start[];
extern const InitFn __init_array_end[];

/// The image's entry point (an image defines it instead of main: C++ may not call main).
int sftc_image_main();
[[noreturn]] void Reset_Handler();
[[noreturn]] void reset_continue();
[[noreturn]] void Fault_Handler();
void Default_Handler();
}

using namespace sftc::hal::cortex_m;

// -mfloat-abi=hard: the compiler may use FPU registers anywhere, so CP10/CP11 are enabled before
// any C++ code runs (in a naked prologue with no FP instruction), which then continues here.
extern "C" [[gnu::used]] void reset_continue() {
  std::uint32_t* dst = __data_start;
  const std::uint32_t* src = __data_load;
  while (dst < __data_end) *dst++ = *src++;
  for (std::uint32_t* p = __bss_start; p < __bss_end; ++p) *p = 0;
  for (const InitFn* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (const InitFn* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  semihosting::exit(sftc_image_main() == 0);
}

extern "C" [[gnu::naked]] void Reset_Handler() {
  asm volatile(
      "ldr r0, =0xE000ED88\n"  // CPACR
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"  // CP10, CP11 full access
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "ldr r0, =__stack_top\n"
      "mov sp, r0\n"
      "b reset_continue\n");
}

extern "C" void Fault_Handler() {
  semihosting::write("FATAL: hard fault\n");
  semihosting::exit(false);
}

/// _sbrk's stand-in (linker/mps2.ld PROVIDEs _sbrk only if newlib's malloc references it).
extern "C" [[gnu::used, gnu::section(".text.sftc_sbrk_trap")]] void* sftc_sbrk_trap(
    std::ptrdiff_t /*increment*/) {
  return reinterpret_cast<void*>(-1);  // (void*)-1: no memory
}

extern "C" void Default_Handler() {
  semihosting::write("FATAL: unexpected interrupt\n");
  semihosting::exit(false);
}

namespace {
using Vector = void (*)();
constexpr std::size_t kVectors = 16 + 32;  // system exceptions + the mps2 boards' first IRQs

struct VectorTable {
  std::uint32_t* initial_sp;
  Vector handlers[kVectors - 1];
};

[[gnu::section(".isr_vector"), gnu::used]] const VectorTable g_vectors = {
    __stack_top,
    {
        Reset_Handler,  // 1 reset
        Fault_Handler,  // 2 NMI
        Fault_Handler,  // 3 hard fault
        Fault_Handler,  // 4 memory management
        Fault_Handler,  // 5 bus fault
        Fault_Handler,  // 6 usage fault
        nullptr,         nullptr,         nullptr,         nullptr,
        Default_Handler,  // 11 SVCall
        Default_Handler,  // 12 debug monitor
        nullptr,
        Default_Handler,  // 14 PendSV
        SysTick_Handler,  // 15 SysTick
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
        Default_Handler, Default_Handler,
    }};
}  // namespace
