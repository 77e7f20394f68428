# libFuzzer targets (clang only): the log parsers, the DBC reader, the firmware frame decoders and
# the udp transport's datagram decoders.
# Built by the `fuzz` preset (CMakePresets.json: clang++-14, ASan + UBSan, every library compiled
# with -fsanitize=fuzzer-no-link) and run for a bounded time by tools/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SFTC_FUZZ needs clang (libFuzzer); use the fuzz preset (clang++-14)")
endif()
set(sftc_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

# The log readers straight from sil/canlog: the host tree and its packages are not needed.
add_library(sftc_fuzz_can_log STATIC
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/candump_log.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/asc_log.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/can_log.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/dbc.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/byte_input.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/frame_source.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/blf_log.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/trc_log.cpp
  ${PROJECT_SOURCE_DIR}/sil/canlog/src/frame_sink.cpp)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # BLF reading
target_include_directories(sftc_fuzz_can_log PUBLIC ${PROJECT_SOURCE_DIR}/sil/canlog/include)
target_link_libraries(sftc_fuzz_can_log PUBLIC sftc_hal ZLIB::ZLIB PkgConfig::LIBDEFLATE
  PRIVATE sftc_warnings)

foreach(target IN ITEMS fuzz_candump_line fuzz_asc_line fuzz_dbc fuzz_frame_decoders fuzz_blf fuzz_gzip fuzz_trc
                       fuzz_udp_datagram)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE ${sftc_fuzz_flags})
  target_link_options(${target} PRIVATE ${sftc_fuzz_flags})
  target_link_libraries(${target} PRIVATE sftc_warnings)
endforeach()
target_link_libraries(fuzz_candump_line PRIVATE sftc_fuzz_can_log)
target_link_libraries(fuzz_asc_line PRIVATE sftc_fuzz_can_log)
target_link_libraries(fuzz_dbc PRIVATE sftc_fuzz_can_log)
target_link_libraries(fuzz_blf PRIVATE sftc_fuzz_can_log)
target_link_libraries(fuzz_gzip PRIVATE sftc_fuzz_can_log)
target_link_libraries(fuzz_trc PRIVATE sftc_fuzz_can_log)
target_link_libraries(fuzz_frame_decoders PRIVATE sftc_protocol)
# The transport's codec alone (the Linux port itself is not needed).
target_sources(fuzz_udp_datagram PRIVATE ${PROJECT_SOURCE_DIR}/hal/linux/src/udp_can_datagram.cpp)
target_include_directories(fuzz_udp_datagram PRIVATE ${PROJECT_SOURCE_DIR}/hal/linux/include)
target_link_libraries(fuzz_udp_datagram PRIVATE sftc_hal)
add_custom_target(sftc_fuzz_targets DEPENDS fuzz_candump_line fuzz_asc_line fuzz_dbc fuzz_frame_decoders fuzz_blf
                  fuzz_gzip fuzz_trc fuzz_udp_datagram)
