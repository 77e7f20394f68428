#include "hal/linux/can_error_frame.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

namespace sftc::hal {

BusState bus_state_after_error_frame(BusState current, std::uint32_t can_id,
                                     const std::uint8_t (&data)[8]) {
  if ((can_id & CAN_ERR_BUSOFF) != 0U) return BusState::kBusOff;
  if ((can_id & CAN_ERR_RESTARTED) != 0U) return BusState::kErrorActive;
  if ((can_id & CAN_ERR_CRTL) == 0U) return current;
  const std::uint8_t controller = data[1];
  if ((controller & CAN_ERR_CRTL_ACTIVE) != 0U) return BusState::kErrorActive;
  if (current == BusState::kBusOff) return current;
  if ((controller & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
    return BusState::kErrorPassive;
  }
  if ((controller & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
    return BusState::kErrorWarning;
  }
  return current;  // overflow reports and the like say nothing about fault confinement
}

}  // namespace sftc::hal
