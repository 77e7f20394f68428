// libFuzzer: the CAN-over-UDP transport's decoders (hal/linux udp_can_datagram.hpp) on arbitrary
// datagrams, as a hostile sender on the loopback can make them. Whatever decodes as kValid must be
// valid CAN frames that encode and decode back to the same frames.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/linux/udp_can_datagram.hpp"

namespace hal = sftc::hal;

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

bool same(const hal::CanFrame& a, const hal::CanFrame& b) {
  if (a.id != b.id || a.extended != b.extended || a.fd != b.fd || a.brs != b.brs || a.len != b.len)
    return false;
  for (std::size_t i = 0; i < a.len; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

std::uint32_t u32_at(const std::uint8_t* data, std::size_t size, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4 && at + i < size; ++i) v |= std::uint32_t{data[at + i]} << (8 * i);
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The session the datagram names (where each format keeps it), and none.
  for (const std::uint32_t session :
       {0U, u32_at(data, size, hal::kUdpCanHeaderBytes), u32_at(data, size, 4)}) {
    hal::CanFrame frame;
    if (hal::decode_udp_can_datagram(data, size, frame, session) == hal::DatagramVerdict::kValid) {
      require(hal::frame_is_valid(frame));
      std::array<std::uint8_t, hal::kUdpCanMaxDatagramBytes> again{};
      const std::size_t n = hal::encode_udp_can_datagram(frame, again, session);
      hal::CanFrame back;
      require(hal::decode_udp_can_datagram(again.data(), n, back, session) ==
              hal::DatagramVerdict::kValid);
      require(same(frame, back));
    }
    std::array<hal::CanFrame, hal::kUdpCanMaxBurstFrames> frames{};
    std::size_t count = 0;
    std::uint64_t sent_ns = 0;
    if (session != 0 && hal::decode_udp_can_burst(data, size, frames, count, session, sent_ns) ==
                            hal::DatagramVerdict::kValid) {
      require(count >= 1 && count <= hal::kUdpCanMaxBurstFrames);
      for (std::size_t i = 0; i < count; ++i) require(hal::frame_is_valid(frames[i]));
      std::array<std::uint8_t, hal::kUdpCanMaxBurstBytes> again{};
      const std::size_t n =
          hal::encode_udp_can_burst(frames.data(), count, again, session, sent_ns);
      std::array<hal::CanFrame, hal::kUdpCanMaxBurstFrames> back{};
      std::size_t back_count = 0;
      std::uint64_t back_sent_ns = 0;
      require(hal::decode_udp_can_burst(again.data(), n, back, back_count, session, back_sent_ns) ==
              hal::DatagramVerdict::kValid);
      require(back_count == count && back_sent_ns == sent_ns);
      for (std::size_t i = 0; i < count; ++i) require(same(frames[i], back[i]));
    }
  }
  return 0;
}
