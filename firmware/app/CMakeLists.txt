# The ECU application: firmware core + protocol behind the HAL's CanPort (portable, no heap).
add_library(sftc_ecu_app src/ecu_app.cpp)
target_include_directories(sftc_ecu_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_ecu_app PUBLIC sftc_firmware sftc_protocol sftc_hal PRIVATE sftc_warnings)
target_compile_options(sftc_ecu_app PRIVATE -fno-exceptions -fno-rtti)
