cmake_minimum_required(VERSION 3.25)
project(suspension_ftc VERSION 0.1.0 LANGUAGES CXX)

# Layout = architecture (README "Layout"); each layer includes and links only the ones below it,
# checked by tools/check-layers.py (ctest label lint):
#   hal/       the interfaces the firmware app sees, one folder per platform
#   firmware/  vehicle -> control -> protocol -> app -> image (the MCU image's wiring)
#   plant/     host-only physics (double precision) on the vehicle parameters; knows nothing of CAN
#   sil/       canlog -> experiment -> bus -> report -> cli, and replay: processes and files
#   tools/     scripts only
option(SFTC_BUILD_HOST "Build the host plant, SIL runner and tests" ON)
option(SFTC_FIRMWARE_DOUBLE "Build the firmware core in double instead of float" OFF)
option(SFTC_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_library(sftc_warnings INTERFACE)
target_compile_options(sftc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wdouble-promotion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference -Werror)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(hal)
add_subdirectory(firmware)
if(SFTC_FUZZ)
  add_subdirectory(tests/fuzz)  # the log parsers and frame decoders under libFuzzer (tools/fuzz.sh)
endif()

# Cross targets (tools/toolchains set SFTC_TARGET): the target images and tests of tests/target.
if(DEFINED SFTC_TARGET)
  enable_testing()
  add_subdirectory(tests/target)
endif()

if(SFTC_BUILD_HOST)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3.11 REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(Catch2 2.13 REQUIRED)
  add_subdirectory(plant)
  add_subdirectory(sil)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SFTC_BUILD_HOST)
  add_subdirectory(tests/target/host)  # the golden-vector generator the target tests replay
endif()
