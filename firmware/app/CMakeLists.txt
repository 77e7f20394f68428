# The ECU application: the control core and the protocol behind the HAL's CanPort (portable, no
# heap): E2E and range checks, the link supervisor, the one lockstep loop.
add_library(sftc_ecu_app src/ecu_app.cpp)
target_include_directories(sftc_ecu_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_ecu_app PUBLIC sftc_control sftc_protocol sftc_hal PRIVATE sftc_warnings)
target_compile_options(sftc_ecu_app PRIVATE -fno-exceptions -fno-rtti)
