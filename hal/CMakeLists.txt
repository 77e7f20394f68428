# The interfaces the firmware app sees (clock, CAN port); platform folders come with the SIL issue.
add_library(sftc_hal INTERFACE)
target_include_directories(sftc_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
