# CAN log files (candump -L, Vector ASC, format detection) and DBC files: host code about files, on
# the HAL's frame type only (also built alone by tests/fuzz).
add_library(sftc_canlog src/candump_log.cpp src/asc_log.cpp src/can_log.cpp src/dbc.cpp)
target_include_directories(sftc_canlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_canlog PUBLIC sftc_hal PRIVATE sftc_warnings)
