// libFuzzer: the firmware's frame decoders (firmware/protocol messages.hpp) on arbitrary payloads
// of any length. The first byte picks the frame. A payload decoded as kOk must encode back to the
// same raw value in every signal but the CRC (the codec's quantization is exact on its own grid;
// the CRC also covers unused bits, which encode() writes as 0).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "protocol/messages.hpp"
#include "protocol/signal.hpp"
#include "protocol/suspension_dbc.hpp"

static_assert(sftc::protocol::dbc::kSensors.signals[0].length_bits == 8,
              "signal 0 of each frame is its CRC");

namespace protocol = sftc::protocol;

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

template <typename Frame>
void check(const protocol::FrameDescriptor& d, const std::uint8_t* payload, std::size_t size) {
  Frame frame{};
  std::uint8_t alive = 0;
  const protocol::CodecStatus status = protocol::decode(payload, size, frame, alive);
  if (status != protocol::CodecStatus::kOk) return;
  require(size == d.length_bytes);
  std::array<std::uint8_t, 64> again{};
  require(protocol::encode(frame, alive, again.data(), again.size()) == protocol::CodecStatus::kOk);
  for (std::size_t i = 1; i < d.signal_count; ++i) {  // signal 0 is the CRC
    require(protocol::read_raw(d.signals[i], payload, size) ==
            protocol::read_raw(d.signals[i], again.data(), size));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* payload = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 4U) {
    case 0:
      check<protocol::SyncFrame>(protocol::dbc::kSync, payload, n);
      break;
    case 1:
      check<protocol::SensorFrame>(protocol::dbc::kSensors, payload, n);
      break;
    case 2:
      check<protocol::ValveCommandFrame>(protocol::dbc::kValveCommand, payload, n);
      break;
    default:
      check<protocol::EcuStatusFrame>(protocol::dbc::kEcuStatus, payload, n);
      break;
  }
  return 0;
}
