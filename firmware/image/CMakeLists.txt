# The ECU image for the mps2 boards (cortex-m4f / cortex-m7 presets): the ECU app behind
# McuCanPort on the loopback driver, paced by SysTick. It wires the firmware onto the Cortex-M HAL,
# so it sits above both.
sftc_add_image(sftc_ecu_skeleton main.cpp)
target_link_libraries(sftc_ecu_skeleton PRIVATE sftc_ecu_app)
