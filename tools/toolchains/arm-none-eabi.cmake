# Shared part of the bare-metal Cortex-M toolchain files (cortex-m4f.cmake, cortex-m7.cmake):
# arm-none-eabi-g++ with newlib-nano, no exceptions/RTTI, section-per-function so that
# --gc-sections keeps only what the image reaches, and a map file per executable (tools/check-no-heap.py
# reads it to say who pulled a symbol in). The including file sets SFTC_TARGET and SFTC_MCU_FLAGS.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
# No OS to link a test program against: try_compile builds a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(SFTC_TARGET_COMMON_FLAGS
    "${SFTC_MCU_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-unwind-tables -fno-asynchronous-unwind-tables -ffunction-sections -fdata-sections -ffp-contract=off")
set(CMAKE_C_FLAGS_INIT "${SFTC_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${SFTC_TARGET_COMMON_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${SFTC_MCU_FLAGS}")
# newlib-nano, our own startup (hal/cortex_m/src/startup.cpp), no crt0, no syscall stubs: anything
# that needs _sbrk or another syscall fails to link instead of quietly getting a heap.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${SFTC_MCU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections -Wl,--cref")

# Header-only host packages (Eigen) are architecture independent: look for them on the host too.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

set(SFTC_BUILD_HOST OFF CACHE BOOL "Build the host plant, SIL runner and tests" FORCE)
