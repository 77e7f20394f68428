#pragma once
// How a SocketCAN error frame (CAN_ERR_FLAG set, linux/can/error.h) moves the bus state. Pure, so
// the mapping is tested on hosts without AF_CAN.
#include <cstdint>

#include "hal/can_port.hpp"

namespace sftc::hal {

/// can_id: the error frame's id (CAN_ERR_* class bits); data: its 8 payload bytes.
/// CAN_ERR_BUSOFF -> BUS_OFF; CAN_ERR_RESTARTED or CAN_ERR_CRTL_ACTIVE -> ERROR_ACTIVE;
/// CAN_ERR_CRTL passive/warning bits -> ERROR_PASSIVE / ERROR_WARNING. Bus-off is left only by a
/// restart or recovery report: a late warning must not make a dead controller look alive.
BusState bus_state_after_error_frame(BusState current, std::uint32_t can_id,
                                     const std::uint8_t (&data)[8]);

}  // namespace sftc::hal
