# Cortex-M7 (FPv5, double-precision FPU, hard-float ABI); runs on qemu's mps2-an500.
# cmake --preset cortex-m7
set(SFTC_TARGET cortex-m7 CACHE STRING "Cross target (tools/toolchains)")
set(SFTC_QEMU_MACHINE mps2-an500 CACHE STRING "qemu-system-arm -M for the target tests")
set(SFTC_MCU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
