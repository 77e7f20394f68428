# The portable firmware core: Eigen (fixed-size) and the HAL interfaces only.
add_library(sftc_firmware_params INTERFACE)
target_include_directories(sftc_firmware_params INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(sftc_firmware
  src/levant_differentiator.cpp
  src/allocation.cpp
  src/chassis_smc.cpp
  src/corner_loop.cpp
  src/adaptive_pid.cpp
  src/pressure_smc.cpp
  src/effectiveness_estimator.cpp
  src/dead_corner_reference.cpp
  src/controller.cpp)
target_include_directories(sftc_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_firmware PUBLIC Eigen3::Eigen sftc_hal PRIVATE sftc_warnings)
# Fixed-size Eigen needs no heap; disable the parts that could reach for one or throw.
target_compile_definitions(sftc_firmware PRIVATE EIGEN_NO_IO EIGEN_MPL2_ONLY)
if(SFTC_FIRMWARE_DOUBLE)
  target_compile_definitions(sftc_firmware PUBLIC SFTC_FIRMWARE_DOUBLE)
endif()
if(SFTC_EIGEN_RUNTIME_NO_MALLOC)
  target_compile_definitions(sftc_firmware PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()
target_compile_options(sftc_firmware PRIVATE -fno-exceptions -fno-rtti)
add_subdirectory(protocol)
add_subdirectory(app)
