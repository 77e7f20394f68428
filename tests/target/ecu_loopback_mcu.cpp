// The M4 port skeleton end to end: the firmware app (EcuApp in the app's lockstep loop) behind
// McuCanPort on the loopback CAN mock, paced by SysTick. The far end of the mock plays the plant:
// each period it sends SENSORS (the golden inputs) and SYNC(k), the lockstep loop services its
// port, and the VALVE_CMD it answers with is compared with the payload the host's EcuApp produced
// for the same frames: byte for byte with the scalar host build, within one 5 µm LSB with the SSE
// host build (a sub-µm difference can round to the neighbouring LSB; golden_compare.hpp).
#include <cstring>

#include "app/ecu_app.hpp"
#include "app/lockstep_ecu.hpp"
#include "control/gain_sets.hpp"
#include "golden_format.hpp"
#include "golden_frames.hpp"
#include "golden_sample.hpp"
#include "hal/cortex_m/loopback_can.hpp"
#include "hal/cortex_m/mcu_can_port.hpp"
#include "hal/cortex_m/semihosting.hpp"
#include "hal/cortex_m/static_object.hpp"
#include "hal/cortex_m/systick.hpp"
#include "valve_compare.hpp"

namespace {
using namespace sftc;
using namespace sftc::hal::cortex_m;
namespace sh = sftc::hal::cortex_m::semihosting;

LoopbackCanBus g_bus;
StaticObject<SysTick> g_tick;
StaticObject<McuCanPort> g_port;
StaticObject<app::EcuApp> g_ecu;
StaticObject<app::LockstepEcu> g_loop;

bool fail(const char* what) {
  sh::Line line;
  line << "RESULT FAIL: " << what;
  line.flush();
  return false;
}

bool run() {
  static char cmdline[512];
  if (!sh::command_line(cmdline, sizeof cmdline)) return fail("no semihosting command line");
  // "IMAGE GOLDEN SCALAR"
  char* scalar_path = std::strrchr(cmdline, ' ');
  if (scalar_path == nullptr) return fail("usage: arg=IMAGE,arg=GOLDEN,arg=SCALAR");
  *scalar_path++ = '\0';
  char* golden_path = std::strrchr(cmdline, ' ');
  if (golden_path == nullptr) return fail("usage: arg=IMAGE,arg=GOLDEN,arg=SCALAR");
  ++golden_path;
  const int fd = sh::open_read(golden_path);
  const int fd_scalar = sh::open_read(scalar_path);
  if (fd < 0 || fd_scalar < 0) return fail("cannot open the golden files");
  std::uint8_t header_bytes[golden::kHeaderBytes];
  golden::Header header;
  golden::Header header_scalar;
  if (sh::read(fd, header_bytes, sizeof header_bytes) != sizeof header_bytes ||
      !golden::read_header(header_bytes, header) ||
      sh::read(fd_scalar, header_bytes, sizeof header_bytes) != sizeof header_bytes ||
      !golden::read_header(header_bytes, header_scalar) ||
      header.records != header_scalar.records) {
    return fail("not golden-vector files of this build");
  }
  SysTick& tick = g_tick.emplace(header.period_us);
  CanDriver& plant = g_bus.peer_end();
  if (g_bus.ecu_end().start(CanBitTiming{}) != hal::ErrorCode::kOk ||
      plant.start(CanBitTiming{}) != hal::ErrorCode::kOk) {
    return fail("CAN start");
  }
  McuCanPort& port = g_port.emplace(g_bus.ecu_end(), tick);
  const fw::ControllerParams params = golden::params_for_law(header.law);
  app::EcuApp& ecu = g_ecu.emplace(params, app::SupervisorConfig{});
  app::LockstepEcu& loop = g_loop.emplace(ecu, app::period_us_of(params));

  std::uint32_t exact = 0, within_lsb = 0, scalar_exact = 0, answered = 0, overruns = 0,
                printed = 0;
  std::uint8_t bytes[golden::kRecordBytes];
  std::uint8_t scalar_bytes[golden::kRecordBytes];
  for (std::uint32_t k = 0; k < header.records; ++k) {
    if (sh::read(fd, bytes, sizeof bytes) != sizeof bytes ||
        sh::read(fd_scalar, scalar_bytes, sizeof scalar_bytes) != sizeof scalar_bytes) {
      return fail("golden file truncated");
    }
    golden::Record r;
    golden::Record rs;
    golden::read_record(bytes, r);
    golden::read_record(scalar_bytes, rs);
    overruns += tick.wait_next();
    // The plant's side of the bus, then the ECU's loop body (as its RX interrupt + tick would).
    if (plant.transmit(golden::sensors_frame(r, k)) != hal::ErrorCode::kOk ||
        plant.transmit(golden::sync_frame(k)) != hal::ErrorCode::kOk) {
      return fail("the mock bus refused a plant frame");
    }
    port.on_rx_interrupt();
    loop.service(port);
    hal::CanFrame frame;
    bool got = false;
    while (plant.receive(frame) == hal::ErrorCode::kOk) {
      if (frame.id != protocol::dbc::kValveCommand.can_id) continue;  // ECU_STATUS
      got = true;
      const target::ValveMatch m = target::compare_valve(frame, r.valve_cmd.data());
      scalar_exact += target::compare_valve(frame, rs.valve_cmd.data()).exact ? 1U : 0U;
      exact += m.exact ? 1U : 0U;
      within_lsb += m.within_one_lsb ? 1U : 0U;
      if (!m.exact && ++printed <= 5U) {
        sh::Line line;
        line << "DIFF k " << k << " max_raw_lsb " << m.max_lsb;
        line.flush();
      }
    }
    answered += got ? 1U : 0U;
  }
  sh::close(fd);
  sh::close(fd_scalar);
  const app::EcuCounters& c = ecu.counters();
  sh::Line line;
  line << "ECU periods " << header.records << " answered " << answered << " bytes_exact_scalar "
       << scalar_exact << " bytes_exact_host " << exact << " host_within_1_lsb " << within_lsb
       << " sensor_frames " << c.sensor_frames << " rejected "
       << (c.bad_crc + c.bad_counter + c.out_of_range) << " missed " << c.missed_cycles
       << " overruns " << overruns << " mode " << static_cast<std::uint32_t>(ecu.mode());
  line.flush();
  if (answered != header.records) return fail("the ECU did not answer every SYNC");
  if (c.sensor_frames != header.records || c.missed_cycles != 0U) return fail("frames lost");
  if (scalar_exact != header.records) return fail("VALVE_CMD differs from the scalar host's");
  if (within_lsb != header.records) return fail("VALVE_CMD differs from the host by > 1 LSB");
  line << "RESULT PASS";
  line.flush();
  return true;
}

}  // namespace

extern "C" int sftc_image_main() {
  return run() ? 0 : 1;
}
