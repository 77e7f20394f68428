// The M4 port skeleton: what an ECU image's main looks like. SysTick paces the loop at the control
// period, the CAN driver feeds McuCanPort, EcuNode runs the firmware app. To port to a real MCU
// replace `board_can_driver()` (here the loopback mock, whose far end nobody drives, so the ECU
// stays in INIT with the spools closed) by the peripheral's driver and call
// `port.on_rx_interrupt()` from its RX interrupt (hal/cortex_m/README.md).
#include "firmware/gain_sets.hpp"
#include "hal/cortex_m/loopback_can.hpp"
#include "hal/cortex_m/mcu_can_port.hpp"
#include "hal/cortex_m/semihosting.hpp"
#include "hal/cortex_m/static_object.hpp"
#include "hal/cortex_m/systick.hpp"
#include "port/ecu_node.hpp"

namespace {
using namespace sftc;
using namespace sftc::hal::cortex_m;

LoopbackCanBus g_bus;
CanDriver& board_can_driver() {
  return g_bus.ecu_end();
}

const fw::ControllerParams g_params =
    fw::default_params_for_spool(fw::ControllerKind::kApidSmc, 1.0 / 30.0);
StaticObject<SysTick> g_tick;
StaticObject<McuCanPort> g_port;
StaticObject<EcuNode> g_node;
}  // namespace

extern "C" int sftc_image_main() {
  SysTick& tick = g_tick.emplace(static_cast<std::uint32_t>(g_params.period_s * 1e6F + 0.5F));
  CanDriver& driver = board_can_driver();
  if (driver.start(CanBitTiming{}) != sftc::hal::ErrorCode::kOk) return 1;
  McuCanPort& port = g_port.emplace(driver, tick);
  EcuNode& node = g_node.emplace(g_params, port);
  // A real ECU loops forever; under qemu the skeleton runs 100 periods and reports.
  for (std::uint32_t k = 0; k < 100U; ++k) {
    tick.wait_next();
    node.service();
  }
  semihosting::Line line;
  line << "ecu skeleton: 100 periods, mode " << static_cast<std::uint32_t>(node.app().mode())
       << ", commands sent " << node.app().counters().commands_sent;
  line.flush();
  return 0;
}
