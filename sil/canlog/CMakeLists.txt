# CAN log files and DBC files: host code about files, on the HAL's frame type only (also built alone
# by tests/fuzz). Every format streams (frame_source: candump -L, Vector ASC and BLF, PEAK TRC,
# gzip underneath); frame_sink writes candump, ASC and BLF.
find_package(ZLIB REQUIRED)  # gzip input, BLF writing
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # BLF reading
add_library(sftc_canlog
  src/candump_log.cpp
  src/asc_log.cpp
  src/can_log.cpp
  src/dbc.cpp
  src/byte_input.cpp
  src/frame_source.cpp
  src/blf_log.cpp
  src/trc_log.cpp
  src/frame_sink.cpp)
target_include_directories(sftc_canlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_canlog PUBLIC sftc_hal PRIVATE ZLIB::ZLIB PkgConfig::LIBDEFLATE sftc_warnings)
