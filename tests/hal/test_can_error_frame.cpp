#include <catch2/catch.hpp>

#include <linux/can.h>
#include <linux/can/error.h>

#include "hal/linux/can_error_frame.hpp"

using namespace sftc::hal;

namespace {
// An error frame's payload with only the controller byte (data[1]) set.
struct ControllerReport {
  explicit ControllerReport(std::uint8_t bits) { data[1] = bits; }
  std::uint8_t data[8]{};
};
}  // namespace

TEST_CASE("CAN error frame: controller warning and passive bits set the bus state") {
  // Property: CAN_ERR_CRTL data[1] warning -> ERROR_WARNING, passive -> ERROR_PASSIVE.
  CHECK(bus_state_after_error_frame(BusState::kErrorActive, CAN_ERR_CRTL,
                                    ControllerReport(CAN_ERR_CRTL_TX_WARNING).data) ==
        BusState::kErrorWarning);
  CHECK(bus_state_after_error_frame(BusState::kErrorWarning, CAN_ERR_CRTL,
                                    ControllerReport(CAN_ERR_CRTL_RX_PASSIVE).data) ==
        BusState::kErrorPassive);
  CHECK(bus_state_after_error_frame(BusState::kErrorPassive, CAN_ERR_CRTL,
                                    ControllerReport(CAN_ERR_CRTL_ACTIVE).data) ==
        BusState::kErrorActive);
}

TEST_CASE("CAN error frame: bus-off holds until the controller restarts") {
  // Property: CAN_ERR_BUSOFF -> BUS_OFF; a later warning keeps BUS_OFF; CAN_ERR_RESTARTED clears
  // it.
  const BusState off = bus_state_after_error_frame(BusState::kErrorPassive, CAN_ERR_BUSOFF,
                                                   ControllerReport(0).data);
  CHECK(off == BusState::kBusOff);
  CHECK(bus_state_after_error_frame(off, CAN_ERR_CRTL,
                                    ControllerReport(CAN_ERR_CRTL_TX_WARNING).data) ==
        BusState::kBusOff);
  CHECK(bus_state_after_error_frame(off, CAN_ERR_RESTARTED, ControllerReport(0).data) ==
        BusState::kErrorActive);
}

TEST_CASE("CAN error frame: reports without a state change leave the state alone") {
  // Property: overflow-only controller reports and other error classes do not move the state.
  CHECK(bus_state_after_error_frame(BusState::kErrorWarning, CAN_ERR_CRTL,
                                    ControllerReport(CAN_ERR_CRTL_RX_OVERFLOW).data) ==
        BusState::kErrorWarning);
  CHECK(bus_state_after_error_frame(BusState::kErrorActive, CAN_ERR_ACK,
                                    ControllerReport(0).data) == BusState::kErrorActive);
}
