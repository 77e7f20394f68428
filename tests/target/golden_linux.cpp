// Golden-vector test on aarch64 Linux (under qemu-aarch64): the host run's recorded inputs through
// the firmware Controller, outputs compared with both references (golden_compare.hpp).
// Built twice: with EIGEN_DONT_VECTORIZE (the same scalar operations as the host's scalar
// reference: must be bit-exact with it, and within 1 µm of the SSE host), and as the product
// build, where Eigen's NEON kernels fuse multiply-adds (vfmaq_f32, whatever -ffp-contract says)
// and so round differently from both x86 references: there the valve commands must agree within
// one 5 µm LSB of the VALVE_CMD encoding (the resolution the valve is commanded with; measured
// max 2.5 µm on synchronous-faults) and the status flags exactly.
// Usage: sftc_golden_test_linux GOLDEN SCALAR   (exit 0 pass, 1 fail, 2 usage or bad file)
#include <cstdio>

#include "control/controller.hpp"
#include "control/gain_sets.hpp"
#include "golden_compare.hpp"
#include "golden_format.hpp"
#include "golden_sample.hpp"

using namespace sftc;

namespace {

struct File {
  std::FILE* f = nullptr;
  golden::Header header{};
  bool open(const char* path) {
    f = std::fopen(path, "rb");
    std::uint8_t bytes[golden::kHeaderBytes];
    return f != nullptr && std::fread(bytes, sizeof bytes, 1, f) == 1 &&
           golden::read_header(bytes, header);
  }
  bool next(golden::Record& r) {
    std::uint8_t bytes[golden::kRecordBytes];
    if (std::fread(bytes, sizeof bytes, 1, f) != 1) return false;
    golden::read_record(bytes, r);
    return true;
  }
  ~File() {
    if (f != nullptr) std::fclose(f);
  }
};

void report(const char* name, const target::GoldenComparison& c) {
  std::printf(
      "MATCH %s records %u spool_bitexact %u pref_bitexact %u rho_bitexact %u flags_equal %u "
      "spool_within_1um %u max_spool_abs_m %.9g\n",
      name, c.records, c.spool_bitexact, c.pref_bitexact, c.rho_bitexact, c.flags_equal,
      c.spool_within_tolerance, static_cast<double>(c.max_spool_abs_m));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: sftc_golden_test_linux GOLDEN SCALAR\n");
    return 2;
  }
  File host;
  File scalar;
  if (!host.open(argv[1]) || !scalar.open(argv[2]) ||
      host.header.records != scalar.header.records || host.header.law != scalar.header.law) {
    std::fprintf(stderr, "sftc_golden_test_linux: %s / %s: not matching golden-vector files\n",
                 argv[1], argv[2]);
    return 2;
  }
  fw::Controller controller(golden::params_for_law(host.header.law));
  target::GoldenComparison vs_host;
  target::GoldenComparison vs_scalar;
  for (std::uint32_t k = 0; k < host.header.records; ++k) {
    golden::Record r;
    golden::Record rs;
    if (!host.next(r) || !scalar.next(rs)) {
      std::fprintf(stderr, "sftc_golden_test_linux: truncated at record %u\n", k);
      return 2;
    }
    const fw::ControlOutput& out = controller.step(golden::sample_of(r), r.t_us);
    vs_host.add(k, out, r);
    vs_scalar.add(k, out, rs);
  }
  report("host", vs_host);
  report("scalar", vs_scalar);
#ifdef EIGEN_DONT_VECTORIZE
  const bool pass =
      vs_host.records >= 2000U && vs_scalar.all_bitexact() && vs_host.all_within_tolerance();
#else
  constexpr float kOneLsb_m = 5e-6F;
  const bool pass = vs_host.records >= 2000U && vs_host.flags_equal == vs_host.records &&
                    vs_host.max_spool_abs_m <= kOneLsb_m && vs_scalar.max_spool_abs_m <= kOneLsb_m;
#endif
  std::printf("RESULT %s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
