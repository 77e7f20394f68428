// Golden-vector test on the Cortex-M images (qemu mps2-an386 / mps2-an500). Replays the host
// run's recorded sensor inputs (file paths as semihosting arguments) through the firmware
// Controller, one step per SysTick period, and compares every output with the host's float
// results: bit for bit against the scalar host reference, within 1 µm against the SSE host build
// (golden_compare.hpp says why). Under qemu -icount shift=0 it also reports, per period, the
// instructions of step() and of each of its parts (ShadowStep), and the stack depth of step()
// (painting); tools/target-costs.py turns those lines into costs.json.
//   "S k step reference smc allocation differentiators apid effectiveness stack_bytes"
#include <cstring>

#include "control/controller.hpp"
#include "control/gain_sets.hpp"
#include "golden_compare.hpp"
#include "golden_format.hpp"
#include "golden_sample.hpp"
#include "hal/cortex_m/semihosting.hpp"
#include "hal/cortex_m/static_object.hpp"
#include "hal/cortex_m/systick.hpp"
#include "instruction_probe.hpp"
#include "shadow_step.hpp"

namespace {
using namespace sftc;
using hal::cortex_m::StaticObject;
using hal::cortex_m::SysTick;
namespace sh = hal::cortex_m::semihosting;

StaticObject<fw::ControllerParams> g_params;
StaticObject<SysTick> g_tick;
StaticObject<fw::Controller> g_controller;
StaticObject<target::ShadowStep> g_shadow;

constexpr std::uint32_t kPaint = 0xC0FFEE11U;
constexpr std::size_t kPaintWords = 2048;  // 8 KiB below the harness frame

[[gnu::always_inline]] inline std::uint32_t* stack_pointer() {
  std::uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

using target::float_bits;
std::uint32_t bits(float v) {
  return float_bits(v);
}

/// Semihosting arguments "IMAGE [--per-step] GOLDEN SCALAR" (split in place).
struct Args {
  const char* golden = nullptr;
  const char* scalar = nullptr;
  bool per_step = false;
};
bool parse_args(char* buf, std::size_t size, Args& args) {
  if (!sh::command_line(buf, size)) return false;
  const char* tokens[6] = {};
  std::size_t n = 0;
  char* p = buf;
  while (*p != '\0' && n < 6) {
    while (*p == ' ') *p++ = '\0';
    if (*p == '\0') break;
    tokens[n++] = p;
    while (*p != '\0' && *p != ' ') ++p;
  }
  std::size_t files = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (std::strcmp(tokens[i], "--per-step") == 0) {
      args.per_step = true;
    } else {
      (files++ == 0 ? args.golden : args.scalar) = tokens[i];
    }
  }
  return files == 2;
}

/// One golden file read record by record through semihosting.
class GoldenReader {
 public:
  bool open(const char* path) {
    fd_ = sh::open_read(path);
    std::uint8_t bytes[golden::kHeaderBytes];
    return fd_ >= 0 && sh::read(fd_, bytes, sizeof bytes) == sizeof bytes &&
           golden::read_header(bytes, header_);
  }
  bool next(golden::Record& r) {
    std::uint8_t bytes[golden::kRecordBytes];
    if (sh::read(fd_, bytes, sizeof bytes) != sizeof bytes) return false;
    golden::read_record(bytes, r);
    return true;
  }
  const golden::Header& header() const { return header_; }
  ~GoldenReader() {
    if (fd_ >= 0) sh::close(fd_);
  }

 private:
  int fd_ = -1;
  golden::Header header_{};
};

void report(const char* name, const target::GoldenComparison& c) {
  sh::Line line;
  line << "MATCH " << name << " records " << c.records << " spool_bitexact " << c.spool_bitexact
       << " pref_bitexact " << c.pref_bitexact << " rho_bitexact " << c.rho_bitexact
       << " flags_equal " << c.flags_equal << " spool_within_1um " << c.spool_within_tolerance
       << " max_spool_abs_m " << c.max_spool_abs_m << " first_spool_mismatch "
       << (c.first_spool_mismatch == 0xFFFFFFFFU
               ? -1
               : static_cast<std::int32_t>(c.first_spool_mismatch));
  line.flush();
}

/// Out of line: inlined into run(), the parameters' float constants push its literal pool out of
/// a VFP load's reach (GNU as: "co-processor offset out of range").
[[gnu::noinline]] const fw::ControllerParams& load_params(std::uint32_t law) {
  return g_params.emplace(golden::params_for_law(law));
}

bool fail(const char* what) {
  sh::Line line;
  line << "RESULT FAIL: " << what;
  line.flush();
  return false;
}

bool run() {
  static char cmdline[512];
  Args args;
  if (!parse_args(cmdline, sizeof cmdline, args)) {
    return fail("usage: -semihosting-config arg=IMAGE[,arg=--per-step],arg=GOLDEN,arg=SCALAR");
  }
  GoldenReader golden_file;
  GoldenReader scalar_file;
  if (!golden_file.open(args.golden) || !scalar_file.open(args.scalar)) {
    return fail("cannot open the golden files, or not golden-vector files of this build");
  }
  const golden::Header& header = golden_file.header();
  if (scalar_file.header().records != header.records) return fail("the two golden files differ");
  sh::Line line;
  if (scalar_file.header().law != header.law) return fail("the two golden files differ");
  line << "GOLDEN records " << header.records << " period_us " << header.period_us << " seed "
       << header.seed << " law " << header.law;
  line.flush();

  SysTick& tick = g_tick.emplace(header.period_us);
  const fw::ControllerParams& params = load_params(header.law);
  fw::Controller& controller = g_controller.emplace(params);
  // The part costs come from a copy of the paper law's step (shadow_step.hpp); a ride-law file is
  // timed as a whole step only.
  const bool parts_timed = header.law == golden::kPaperLaw;
  target::ShadowStep& shadow = g_shadow.emplace(params);
  target::InstructionProbe probe;
  tick.wait_next();
  probe.calibrate();
  // Self-check: 1000 nops must read 1000 instructions (else qemu is not in -icount shift=0 mode
  // and the figures below are not instruction counts).
  const std::int32_t nops = probe.measure([] {
    asm volatile(".rept 1000\n nop\n .endr" ::: "memory");
  });
  line << "PROBE nop1000 " << nops;
  line.flush();

  target::GoldenComparison vs_host;
  target::GoldenComparison vs_scalar;
  std::uint32_t shadow_equal = 0, overruns = 0;
  for (std::uint32_t k = 0; k < header.records; ++k) {
    golden::Record r;
    golden::Record rs;
    if (!golden_file.next(r) || !scalar_file.next(rs)) return fail("golden file truncated");
    const fw::SensorSample y = golden::sample_of(r);
    overruns += tick.wait_next();
    const std::uint32_t period = SysTick::periods();

    std::uint32_t* const sp = stack_pointer();
    for (std::size_t i = 1; i <= kPaintWords; ++i) sp[-static_cast<std::ptrdiff_t>(i)] = kPaint;
    const fw::ControlOutput* out = nullptr;
    const std::int32_t step_instr = probe.measure([&] { out = &controller.step(y, r.t_us); });
    std::size_t deepest = 0;
    for (std::size_t i = kPaintWords; i >= 1; --i) {
      if (sp[-static_cast<std::ptrdiff_t>(i)] != kPaint) {
        deepest = i;
        break;
      }
    }
    target::PartCosts parts;
    if (parts_timed) {
      shadow.step(
          y, [&](auto&& f) { return probe.measure(f); }, parts);
    }
    if (SysTick::periods() != period) ++overruns;  // the step and its probes overran the period

    bool same = parts_timed;
    for (Eigen::Index i = 0; i < 4 && parts_timed; ++i) {
      same = same && bits(shadow.spool_cmd_m()[i]) == bits(out->spool_cmd_m[i]) &&
             bits(shadow.pressure_ref_pa()[i]) == bits(out->pressure_ref_pa[i]) &&
             bits(shadow.effectiveness()[i]) == bits(out->effectiveness[i]);
    }
    shadow_equal += same ? 1U : 0U;
    vs_host.add(k, *out, r);
    vs_scalar.add(k, *out, rs);
    if (args.per_step) {
      line << "S " << k << " " << step_instr << " " << parts.reference << " " << parts.smc << " "
           << parts.allocation << " " << parts.differentiators << " " << parts.apid << " "
           << parts.effectiveness << " " << static_cast<std::uint32_t>(deepest * 4U);
      line.flush();
    }
  }
  report("scalar", vs_scalar);
  report("host", vs_host);
  if (parts_timed) {
    line << "SHADOW equal " << shadow_equal << " of " << header.records;
  } else {
    line << "SHADOW skipped (ride law: whole step only)";
  }
  line.flush();
  line << "OVERRUNS " << overruns;
  line.flush();
  if (vs_scalar.records < 2000U) return fail("fewer than 2000 periods (2 s)");
  if (overruns != 0U) return fail("a step overran its SysTick period");
  if (!vs_scalar.all_bitexact()) return fail("outputs differ from the scalar host reference");
  if (!vs_host.all_within_tolerance()) {
    return fail("valve commands differ from the host's by more than one VALVE_CMD LSB (5 um)");
  }
  line << "RESULT PASS";
  line.flush();
  return true;
}

}  // namespace

extern "C" int sftc_image_main() {
  return run() ? 0 : 1;
}
