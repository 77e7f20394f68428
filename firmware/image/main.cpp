// The M4 port skeleton: what an ECU image's main looks like. SysTick paces the loop at the control
// period, the CAN driver feeds McuCanPort, the app's lockstep loop runs the ECU app. To port to a
// real MCU replace `board_can_driver()` (here the loopback mock, whose far end nobody drives, so
// the ECU stays in INIT with the spools closed) by the peripheral's driver and call
// `port.on_rx_interrupt()` from its RX interrupt (hal/cortex_m/README.md).
#include "app/ecu_app.hpp"
#include "app/lockstep_ecu.hpp"
#include "control/gain_sets.hpp"
#include "hal/cortex_m/loopback_can.hpp"
#include "hal/cortex_m/mcu_can_port.hpp"
#include "hal/cortex_m/semihosting.hpp"
#include "hal/cortex_m/static_object.hpp"
#include "hal/cortex_m/systick.hpp"

namespace {
using namespace sftc;
using namespace sftc::hal::cortex_m;

LoopbackCanBus g_bus;
CanDriver& board_can_driver() {
  return g_bus.ecu_end();
}

const fw::ControllerParams g_params =
    fw::default_params_for_spool(fw::ControllerKind::kApidSmc, kDefaultSpoolTau_s);
StaticObject<SysTick> g_tick;
StaticObject<McuCanPort> g_port;
StaticObject<app::EcuApp> g_ecu;
StaticObject<app::LockstepEcu> g_loop;
}  // namespace

extern "C" int sftc_image_main() {
  SysTick& tick = g_tick.emplace(static_cast<std::uint32_t>(app::period_us_of(g_params)));
  CanDriver& driver = board_can_driver();
  if (driver.start(CanBitTiming{}) != sftc::hal::ErrorCode::kOk) return 1;
  McuCanPort& port = g_port.emplace(driver, tick);
  app::EcuApp& ecu = g_ecu.emplace(g_params, app::SupervisorConfig{});
  app::LockstepEcu& loop = g_loop.emplace(ecu, app::period_us_of(g_params));
  // A real ECU loops forever; under qemu the skeleton runs 100 periods and reports.
  for (std::uint32_t k = 0; k < 100U; ++k) {
    tick.wait_next();
    loop.service(port);
  }
  semihosting::Line line;
  line << "ecu skeleton: 100 periods, mode " << static_cast<std::uint32_t>(ecu.mode())
       << ", commands sent " << ecu.counters().commands_sent;
  line.flush();
  return 0;
}
