# aarch64 Linux (Debian's g++-aarch64-linux-gnu); ctest runs the cross-built tests under
# qemu-aarch64 with the target's sysroot. cmake --preset aarch64-linux
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/usr/aarch64-linux-gnu)
set(SFTC_TARGET aarch64-linux CACHE STRING "Cross target (tools/toolchains)")
# aarch64 has fused multiply-add; keep the float results equal to the x86-64 host's (which has none
# at its baseline ISA) so the golden-vector comparison can be bit-exact.
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")

set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen, Catch2 and nlohmann-json are header-only: their host packages serve the target too.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

set(SFTC_BUILD_HOST OFF CACHE BOOL "Build the host plant, SIL runner and tests" FORCE)
