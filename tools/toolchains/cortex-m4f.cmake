# Cortex-M4F (FPv4-SP, single-precision FPU, hard-float ABI); runs on qemu's mps2-an386.
# cmake --preset cortex-m4f
set(SFTC_TARGET cortex-m4f CACHE STRING "Cross target (tools/toolchains)")
set(SFTC_QEMU_MACHINE mps2-an386 CACHE STRING "qemu-system-arm -M for the target tests")
set(SFTC_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
