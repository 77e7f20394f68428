# The firmware, bottom to top: vehicle (the car's parameters, shared with the plant), control (the
# portable control core), protocol (the CAN codec of sil/protocol/suspension.dbc), app (the ECU
# application behind the HAL's CanPort) and image (the MCU image's wiring, cross presets only).
# Firmware rules everywhere below: no heap, no exceptions, no RTTI.
add_subdirectory(vehicle)
add_subdirectory(control)
add_subdirectory(protocol)
add_subdirectory(app)
if(SFTC_TARGET MATCHES "^cortex-m")
  add_subdirectory(image)
endif()
