# The vehicle's nominal parameters and the corner conventions: header only, depends on nothing.
# The firmware's controller keeps them as its model; the plant draws its true vehicle from them.
add_library(sftc_vehicle INTERFACE)
target_include_directories(sftc_vehicle INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
