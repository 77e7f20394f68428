// libFuzzer: the PEAK TRC reader (sil/canlog/src/trc_log.cpp) through sil/frame_source.hpp on
// arbitrary lines after a header the first input byte picks (versions 1.0 to 2.1, with or without
// $COLUMNS); every frame it accepts must convert to candump and back, and an error must name the
// file and line.
#include <cstddef>
#include <cstdint>
#include <string>

#include "canlog/frame_source.hpp"
#include "fuzz_frame_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kHeaders[] = {
      ";\n",
      ";$FILEVERSION=1.1\n",
      ";$FILEVERSION=1.2\n",
      ";$FILEVERSION=1.3\n;$STARTTIME=42209.4075997106\n",
      ";$FILEVERSION=2.0\n;$COLUMNS=N,O,T,I,d,l,D\n",
      ";$FILEVERSION=2.1\n;$COLUMNS=N,O,T,B,I,d,R,L,D\n",
      ";$FILEVERSION=2.1\n",
      ";$FILEVERSION=2.0\n",
  };
  if (size == 0) return 0;
  std::string bytes = kHeaders[data[0] % 8U];
  bytes.append(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string error;
  auto source = sftc::sil::memory_frame_source(bytes, "fuzz.trc", error);
  if (!source) return 0;
  sftc::sil::LoggedFrame f;
  while (source->next(f)) {
    sftc::fuzz::require(f.frame.len <= (f.frame.fd ? 64U : 8U));
    sftc::fuzz::require_candump_round_trip(f);
  }
  sftc::fuzz::require(source->error().empty() || source->error().rfind("fuzz.trc:", 0) == 0);
  return 0;
}
