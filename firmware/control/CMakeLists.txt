# The portable control core: fixed-size Eigen and the vehicle parameters only (runs on a Cortex-M4F).
add_library(sftc_control
  src/levant_differentiator.cpp
  src/allocation.cpp
  src/chassis_smc.cpp
  src/corner_loop.cpp
  src/adaptive_pid.cpp
  src/pressure_smc.cpp
  src/actuator_model_fdi.cpp
  src/effectiveness_estimator.cpp
  src/dead_corner_reference.cpp
  src/ride_law.cpp
  src/controller.cpp)
target_include_directories(sftc_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_control PUBLIC Eigen3::Eigen sftc_vehicle PRIVATE sftc_warnings)
# Fixed-size Eigen needs no heap; disable the parts that could reach for one or throw.
target_compile_definitions(sftc_control PRIVATE EIGEN_NO_IO EIGEN_MPL2_ONLY)
if(SFTC_FIRMWARE_DOUBLE)
  target_compile_definitions(sftc_control PUBLIC SFTC_FIRMWARE_DOUBLE)
endif()
if(SFTC_EIGEN_RUNTIME_NO_MALLOC)
  target_compile_definitions(sftc_control PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()
target_compile_options(sftc_control PRIVATE -fno-exceptions -fno-rtti)
