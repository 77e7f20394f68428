# The Cortex-M target HAL (cortex-m4f / cortex-m7 presets): startup, linker script, SysTick,
# semihosting, the CAN driver interface with McuCanPort and the loopback mock. sftc_add_image()
# links any image of these targets the same way (the ECU image: firmware/image).
set(SFTC_CORE_CLOCK_HZ 25000000 CACHE STRING "Core clock of the board (qemu mps2: 25 MHz)")
set(SFTC_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/linker/mps2.ld CACHE FILEPATH "")

# An OBJECT library: the vector table must be linked even though nothing references it.
add_library(sftc_hal_cortex_m OBJECT
  src/startup.cpp
  src/semihosting.cpp
  src/systick.cpp
  src/mcu_can_port.cpp
  src/loopback_can.cpp)
target_include_directories(sftc_hal_cortex_m PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/hal/inmemory/include)  # FrameRing (header only)
target_compile_definitions(sftc_hal_cortex_m PUBLIC SFTC_CORE_CLOCK_HZ=${SFTC_CORE_CLOCK_HZ}U)
target_link_libraries(sftc_hal_cortex_m PUBLIC sftc_hal PRIVATE sftc_warnings)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(SFTC_ARM_NM arm-none-eabi-nm REQUIRED)

# sftc_add_image(NAME src...): a bare-metal ELF with the mps2 linker script and a map file, checked
# by tools/check-no-heap.py right after linking (the build fails when a heap symbol survives).
# NO_HEAP_CHECK skips the check (only for the check's own negative test).
function(sftc_add_image name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NO_HEAP_CHECK" "" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINK_DEPENDS ${SFTC_LINKER_SCRIPT})
  target_link_libraries(${name} PRIVATE sftc_hal_cortex_m sftc_warnings)
  target_link_options(${name} PRIVATE -T${SFTC_LINKER_SCRIPT}
                      -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  if(arg_NO_HEAP_CHECK)
    return()
  endif()
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-no-heap.py
            --elf $<TARGET_FILE:${name}> --map $<TARGET_FILE_DIR:${name}>/${name}.map
            --nm ${SFTC_ARM_NM}
    COMMENT "No-heap proof of ${name}.elf" VERBATIM)
endfunction()
