// libFuzzer: the ASC reader (canlog/asc_log.hpp), line by line with its header state, and the
// format detection of read_can_text; every frame it accepts must convert to candump and back.
#include <cstddef>
#include <cstdint>
#include <string>

#include "canlog/asc_log.hpp"
#include "canlog/can_log.hpp"
#include "fuzz_frame_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<sftc::sil::LoggedFrame> frames;
  std::string error;
  if (sftc::sil::read_asc_text(text, "fuzz.asc", frames, error)) {
    for (const auto& f : frames) sftc::fuzz::require_candump_round_trip(f);
  } else {
    sftc::fuzz::require(error.rfind("fuzz.asc:", 0) == 0);
  }
  frames.clear();
  sftc::sil::read_can_text(text, "fuzz", frames, error);
  sftc::sil::AscState state;
  sftc::sil::LoggedFrame f;
  bool is_frame = false;
  if (sftc::sil::parse_asc_line(text, state, f, is_frame).empty() && is_frame) {
    sftc::fuzz::require_candump_round_trip(f);
  }
  return 0;
}
