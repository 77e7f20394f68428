// libFuzzer: the candump -L line parser (canlog/candump_log.hpp) on arbitrary bytes; whatever it
// accepts must survive format -> parse unchanged. The whole input also goes through the log reader.
#include <cstddef>
#include <cstdint>
#include <string>

#include "canlog/can_log.hpp"
#include "fuzz_frame_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  sftc::sil::LoggedFrame f;
  if (sftc::sil::parse_candump_line(text, f).empty()) sftc::fuzz::require_candump_round_trip(f);
  std::vector<sftc::sil::LoggedFrame> frames;
  std::string error;
  if (sftc::sil::read_candump_text(text, "fuzz.log", frames, error)) {
    for (const auto& frame : frames) sftc::fuzz::require_candump_round_trip(frame);
  } else {
    sftc::fuzz::require(error.rfind("fuzz.log:", 0) == 0);
  }
  return 0;
}
