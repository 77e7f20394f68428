// sftc-golden-replay: the scalar reference of the golden vectors. Reads a golden file, steps its
// recorded inputs through the firmware core and the ECU app built with EIGEN_DONT_VECTORIZE (the
// same float operations in the same order as the Cortex-M code, which has no SIMD), and writes
// the same file with those outputs. See golden_compare.hpp for why there are two references.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/ecu_app.hpp"
#include "control/gain_sets.hpp"
#include "golden_format.hpp"
#include "golden_frames.hpp"

#ifndef EIGEN_DONT_VECTORIZE
#error "sftc-golden-replay must be built with EIGEN_DONT_VECTORIZE (the scalar reference)"
#endif

using namespace sftc;

namespace {

class CapturePort final : public hal::CanPort {
 public:
  hal::ErrorCode send(const hal::CanFrame& frame) override {
    if (frame.id == protocol::dbc::kValveCommand.can_id) valve = frame;
    return hal::ErrorCode::kOk;
  }
  hal::ErrorCode receive(hal::CanFrame& /*frame*/) override { return hal::ErrorCode::kEmpty; }
  hal::BusState state() const override { return hal::BusState::kErrorActive; }
  const hal::CanCounters& counters() const override { return counters_; }
  hal::CanFrame valve{};

 private:
  hal::CanCounters counters_{};
};

int usage(const char* msg) {
  std::fprintf(stderr,
               "sftc-golden-replay: %s\nUsage: sftc-golden-replay --in GOLDEN --out SCALAR\n"
               "Exit status: 0 written, 1 I/O error or bad file, 2 usage.\n",
               msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string in_path, out_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "sftc-golden-replay: scalar (EIGEN_DONT_VECTORIZE) outputs for a golden file\n"
          "Usage: sftc-golden-replay --in GOLDEN --out SCALAR\n"
          "Exit status: 0 written, 1 I/O error or bad file, 2 usage.\n");
      return 0;
    }
    if ((a == "--in" || a == "--out") && i + 1 < argc) {
      (a == "--in" ? in_path : out_path) = argv[++i];
    } else {
      return usage(("unknown argument '" + a + "'").c_str());
    }
  }
  if (in_path.empty() || out_path.empty()) return usage("--in and --out are required");
  std::FILE* in = std::fopen(in_path.c_str(), "rb");
  if (in == nullptr) {
    std::fprintf(stderr, "sftc-golden-replay: %s: cannot open\n", in_path.c_str());
    return 1;
  }
  std::uint8_t header_bytes[golden::kHeaderBytes];
  golden::Header h;
  if (std::fread(header_bytes, sizeof header_bytes, 1, in) != 1 ||
      !golden::read_header(header_bytes, h)) {
    std::fprintf(stderr, "sftc-golden-replay: %s: not a golden-vector file of this build\n",
                 in_path.c_str());
    std::fclose(in);
    return 1;
  }
  const fw::ControllerParams params = golden::params_for_law(h.law);
  fw::Controller controller(params);
  app::EcuApp ecu(params, app::SupervisorConfig{});
  app::LockstepEcu lockstep(ecu, h.period_us);
  CapturePort port;
  std::vector<golden::Record> records;
  std::uint8_t bytes[golden::kRecordBytes];
  for (std::uint32_t k = 0; k < h.records; ++k) {
    if (std::fread(bytes, sizeof bytes, 1, in) != 1) {
      std::fprintf(stderr, "sftc-golden-replay: %s: truncated at record %u\n", in_path.c_str(), k);
      std::fclose(in);
      return 1;
    }
    golden::Record r;
    golden::read_record(bytes, r);
    const fw::ControlOutput& o = controller.step(golden::sample_of(r), r.t_us);
    golden::store_outputs(o, r);
    golden::ecu_cycle(lockstep, r, k, port);
    r.valve_cmd.fill(0);
    std::copy_n(port.valve.data.begin(), port.valve.len, r.valve_cmd.begin());
    records.push_back(r);
  }
  std::fclose(in);
  std::FILE* out = std::fopen(out_path.c_str(), "wb");
  if (out == nullptr) {
    std::fprintf(stderr, "sftc-golden-replay: %s: cannot open for writing\n", out_path.c_str());
    return 1;
  }
  golden::write_header(h, header_bytes);
  bool ok = std::fwrite(header_bytes, sizeof header_bytes, 1, out) == 1;
  for (const auto& r : records) {
    golden::write_record(r, bytes);
    ok = ok && std::fwrite(bytes, sizeof bytes, 1, out) == 1;
  }
  ok = std::fclose(out) == 0 && ok;
  if (!ok) {
    std::fprintf(stderr, "sftc-golden-replay: %s: write failed\n", out_path.c_str());
    return 1;
  }
  return 0;
}
