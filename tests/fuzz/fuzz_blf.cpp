// libFuzzer: the BLF reader (canlog/blf_log.hpp) through sil/frame_source.hpp on arbitrary bytes
// after a valid file header; every frame it accepts must convert to candump and back, and an error
// must name the file.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "canlog/frame_source.hpp"
#include "fuzz_frame_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(144, '\0');  // the header is fixed so the fuzzer spends its time on objects
  std::memcpy(&bytes[0], "LOGG", 4);
  bytes[4] = static_cast<char>(144);
  bytes.append(reinterpret_cast<const char*>(data), size);
  std::string error;
  auto source = sftc::sil::memory_frame_source(bytes, "fuzz.blf", error);
  if (!source) return 0;
  sftc::sil::LoggedFrame f;
  while (source->next(f)) {
    // candump cannot say a remote FD frame or a raw DLC of a BLF remote frame; those are
    // classic-only
    if (f.frame.rtr) f.raw_dlc = 0;
    sftc::fuzz::require_candump_round_trip(f);
  }
  sftc::fuzz::require(source->error().empty() || source->error().rfind("fuzz.blf:", 0) == 0);
  return 0;
}
