// libFuzzer: the run-time DBC reader (canlog/dbc.hpp) on arbitrary text, and decoding a fixed
// payload through every signal it accepts (Intel, Motorola, signed, float).
#include <array>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "canlog/dbc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  sftc::sil::Dbc dbc;
  if (!sftc::sil::parse_dbc(in, "fuzz.dbc", dbc).empty()) return 0;
  std::array<std::uint8_t, 64> payload{};
  for (std::size_t i = 0; i < payload.size(); ++i)
    payload[i] = static_cast<std::uint8_t>(i * 37U + 11U);
  volatile double sink = 0;
  for (const auto& m : dbc.messages) {
    for (const auto& s : m.signals)
      sink = sink + sftc::sil::dbc_physical(s, payload.data(), m.length);
  }
  return 0;
}
