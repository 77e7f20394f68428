#include <catch2/catch.hpp>

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "frame_fixtures.hpp"
#include "hal/linux/realtime.hpp"
#include "hal/linux/udp_can_datagram.hpp"
#include "hal/linux/udp_can_port.hpp"
#include "udp_test_ports.hpp"

using namespace sftc::hal;
using sftc::hal::test::classic_frame;
using sftc::hal::test::fd64_frame;
using sftc::hal::test::free_udp_base_port;
using sftc::hal::test::receive_within;
using sftc::hal::test::same_frame;

namespace {

// Long enough for a loaded CI machine; loopback delivery is normally immediate.
constexpr int kDeliveryTimeoutMs = 1000;
// When a frame must NOT arrive: the positive deliveries were already awaited, so a short wait.
constexpr int kAbsenceTimeoutMs = 20;

/// Loopback delivers a sendmmsg's datagrams within the call, unless a loaded kernel defers the
/// work to ksoftirqd: a test that counts a batch gives that time to finish first.
void settle_loopback() {
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

UdpCanPort::Config bus_config(std::uint16_t base_port, bool receive_own = false) {
  UdpCanPort::Config config;
  config.base_port = base_port;
  config.receive_own_messages = receive_own;
  return config;
}

/// The same on a session bus (a run's own: bursts, foreign sessions dropped).
UdpCanPort::Config session_config(std::uint16_t base_port, std::uint32_t session) {
  UdpCanPort::Config config = bus_config(base_port);
  config.session = session;
  return config;
}

void open_or_fail(UdpCanPort& port, const UdpCanPort::Config& config) {
  std::string error;
  REQUIRE(port.open(config, error) == ErrorCode::kOk);
}

/// A plain UDP socket on 127.0.0.1:port that sees the raw datagrams, each with the kernel's
/// nanosecond receive time: how many datagrams came, in which format, and in which order a
/// sender's datagrams reached two sockets.
class RawPeer {
 public:
  explicit RawPeer(std::uint16_t port) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    const int on = 1;
    REQUIRE(setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) == 0);
    const sockaddr_in local = endpoint(port);
    REQUIRE(bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) == 0);
  }
  ~RawPeer() { close(fd_); }
  RawPeer(const RawPeer&) = delete;
  RawPeer& operator=(const RawPeer&) = delete;

  void send_to(std::uint16_t port, const CanFrame& frame, std::uint32_t session) const {
    std::array<std::uint8_t, kUdpCanMaxDatagramBytes> bytes{};
    send_bytes(port, bytes.data(), encode_udp_can_datagram(frame, bytes, session));
  }
  void send_bytes(std::uint16_t port, const std::uint8_t* bytes, std::size_t size) const {
    const sockaddr_in to = endpoint(port);
    REQUIRE(sendto(fd_, bytes, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)) ==
            static_cast<ssize_t>(size));
  }
  struct Datagram {
    std::vector<std::uint8_t> bytes;
    std::int64_t stamp_ns = 0;
  };
  /// The next datagram, waiting up to timeout_ms; false when none came.
  bool receive(Datagram& d, int timeout_ms) const {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) != 1) return false;
    std::array<std::uint8_t, 512> bytes{};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control{};
    iovec iov{bytes.data(), bytes.size()};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t size = recvmsg(fd_, &msg, 0);
    REQUIRE(size > 0);
    d.bytes.assign(bytes.begin(), bytes.begin() + size);
    const cmsghdr* c = CMSG_FIRSTHDR(&msg);
    REQUIRE(c != nullptr);
    REQUIRE(c->cmsg_type == SO_TIMESTAMPNS);
    timespec t{};
    std::memcpy(&t, CMSG_DATA(c), sizeof(t));
    d.stamp_ns = static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
    return true;
  }

 private:
  static sockaddr_in endpoint(std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);
    return a;
  }
  int fd_;
};

}  // namespace

TEST_CASE("udp CAN bus endpoints bind consecutive ports of the range") {
  // Property: each endpoint takes the first free port of [base, base + N).
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort first;
  UdpCanPort second;
  open_or_fail(first, bus_config(base));
  open_or_fail(second, bus_config(base));
  CHECK(first.bound_port() == base);
  CHECK(second.bound_port() == base + 1);
}

TEST_CASE("udp CAN bus with two endpoints delivers to the other, not the sender") {
  // Property: SocketCAN semantics across the loopback transport, FD 64 bytes intact.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort sender;
  UdpCanPort receiver;
  open_or_fail(sender, bus_config(base));
  open_or_fail(receiver, bus_config(base));
  const CanFrame sent = fd64_frame(0x18FF0001);
  REQUIRE(sender.send(sent) == ErrorCode::kOk);
  CanFrame received;
  REQUIRE(receive_within(receiver, received, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(same_frame(received, sent));
  CHECK(received.timestamp_us > 0);
  CHECK(receive_within(sender, received, kAbsenceTimeoutMs) == ErrorCode::kEmpty);
  CHECK(sender.counters().tx == 1);
  CHECK(receiver.counters().rx == 1);
}

TEST_CASE("udp CAN bus with three endpoints delivers each frame to both others") {
  // Property: fan-out reaches every other endpoint of the range exactly once.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  std::array<UdpCanPort, 3> ports;
  for (UdpCanPort& port : ports) open_or_fail(port, bus_config(base));
  for (std::size_t from = 0; from < ports.size(); ++from) {
    REQUIRE(ports[from].send(classic_frame(0x200 + static_cast<std::uint32_t>(from))) ==
            ErrorCode::kOk);
  }
  for (std::size_t to = 0; to < ports.size(); ++to) {
    std::uint32_t ids_seen = 0;  // bit per sender
    CanFrame received;
    for (int k = 0; k < 2; ++k) {
      REQUIRE(receive_within(ports[to], received, kDeliveryTimeoutMs) == ErrorCode::kOk);
      ids_seen |= 1U << (received.id - 0x200);
    }
    CHECK(ids_seen == (0x7U & ~(1U << to)));
    CHECK(receive_within(ports[to], received, kAbsenceTimeoutMs) == ErrorCode::kEmpty);
  }
}

TEST_CASE("udp CAN bus echoes own frames when receive-own-messages is set") {
  // Property: CAN_RAW_RECV_OWN_MSGS semantics on the loopback transport.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort echoing;
  open_or_fail(echoing, bus_config(base, true));
  REQUIRE(echoing.send(classic_frame(0x42)) == ErrorCode::kOk);
  CanFrame received;
  REQUIRE(receive_within(echoing, received, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(received.id == 0x42);
}

TEST_CASE("udp CAN bus rejects and counts a corrupted datagram") {
  // Property: a datagram with a bad CRC never reaches the app; errors and bad_crc count it, and
  // a good frame behind it is still delivered.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort sender;
  UdpCanPort receiver;
  open_or_fail(sender, bus_config(base));
  open_or_fail(receiver, bus_config(base));

  std::array<std::uint8_t, kUdpCanMaxDatagramBytes> corrupted{};
  const std::size_t size = encode_udp_can_datagram(classic_frame(0x300), corrupted);
  corrupted[kUdpCanHeaderBytes] ^= 0x80U;
  const int raw = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in target{};
  target.sin_family = AF_INET;
  target.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  target.sin_port = htons(receiver.bound_port());
  REQUIRE(sendto(raw, corrupted.data(), size, 0, reinterpret_cast<const sockaddr*>(&target),
                 sizeof(target)) == static_cast<ssize_t>(size));
  close(raw);
  REQUIRE(sender.send(classic_frame(0x301)) == ErrorCode::kOk);

  CanFrame received;
  REQUIRE(receive_within(receiver, received, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(received.id == 0x301);
  CHECK(receiver.rejects().bad_crc == 1);
  CHECK(receiver.counters().errors == 1);
  CHECK(receiver.counters().rx == 1);
}

TEST_CASE("udp CAN bus refuses a non-loopback address with a clear error") {
  // Property: open() never binds or sends outside 127.0.0.0/8.
  UdpCanPort port;
  UdpCanPort::Config config = bus_config(40000);
  config.address = "192.168.1.10";
  std::string error;
  CHECK(port.open(config, error) == ErrorCode::kInvalidArgument);
  CHECK_THAT(error, Catch::Contains("non-loopback"));
  CHECK(port.read_fd() == -1);
  CHECK(port.send(classic_frame(0x1)) == ErrorCode::kNotOpen);
}

TEST_CASE("udp CAN bus accepts any 127.0.0.0/8 address and rejects garbage") {
  // Property: the loopback check is on the /8, and an unparsable address is an error.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort other_loopback;
  UdpCanPort::Config config = bus_config(base);
  config.address = "127.0.0.2";
  std::string error;
  CHECK(other_loopback.open(config, error) == ErrorCode::kOk);
  UdpCanPort hostname;
  config.address = "localhost";
  CHECK(hostname.open(config, error) == ErrorCode::kInvalidArgument);
  CHECK_THAT(error, Catch::Contains("not an IPv4 address"));
}

TEST_CASE("udp CAN bus reports a full range instead of sharing a port") {
  // Property: with all N ports taken, open() fails and says the bus is full.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  std::array<UdpCanPort, UdpCanPort::kDefaultEndpointCount> ports;
  for (UdpCanPort& port : ports) open_or_fail(port, bus_config(base));
  UdpCanPort one_too_many;
  std::string error;
  CHECK(one_too_many.open(bus_config(base), error) == ErrorCode::kInvalidArgument);
  CHECK_THAT(error, Catch::Contains("bus full"));
}

TEST_CASE("udp CAN send_all hands every frame to every other endpoint, in order") {
  // Property: 6 frames in one call (more than one system-call batch) reach two receivers in
  // order, and the counters count each frame once; an invalid frame is refused, the rest sent.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort sender, a, b;
  open_or_fail(sender, bus_config(base));
  open_or_fail(a, bus_config(base));
  open_or_fail(b, bus_config(base));
  std::array<CanFrame, 6> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i)
    frames[i] = classic_frame(static_cast<std::uint32_t>(0x100 + i));
  REQUIRE(sender.send_all(frames.data(), frames.size()) == ErrorCode::kOk);
  CHECK(sender.counters().tx == frames.size());
  for (UdpCanPort* r : {&a, &b}) {
    for (const CanFrame& f : frames) {
      CanFrame got;
      REQUIRE(receive_within(*r, got, kDeliveryTimeoutMs) == ErrorCode::kOk);
      CHECK(same_frame(got, f));
    }
  }
  CanFrame bad = classic_frame(0x123);
  bad.id = 0x800;  // past the 11-bit range
  const std::array<CanFrame, 2> mixed{bad, classic_frame(0x124)};
  CHECK(sender.send_all(mixed.data(), mixed.size()) == ErrorCode::kInvalidFrame);
  CanFrame got;
  REQUIRE(receive_within(a, got, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(got.id == 0x124);
}

TEST_CASE("udp CAN bus drops and counts another session's datagrams") {
  // Property (issue 12): two runs sharing ports cannot hear each other: endpoints of session 1
  // and session 2 on one range deliver only within their session; the foreign datagrams are
  // counted as rejects.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  auto config = session_config(base, 1);
  UdpCanPort a1, b1;
  open_or_fail(a1, config);
  open_or_fail(b1, config);
  config.session = 2;
  UdpCanPort a2;
  open_or_fail(a2, config);
  REQUIRE(a2.send(classic_frame(0x222)) == ErrorCode::kOk);
  REQUIRE(a1.send(classic_frame(0x111)) == ErrorCode::kOk);
  CanFrame received;
  REQUIRE(receive_within(b1, received, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(received.id == 0x111);
  CHECK(receive_within(b1, received, kAbsenceTimeoutMs) == ErrorCode::kEmpty);
  CHECK(b1.rejects().foreign_session == 1);
  CHECK(receive_within(a2, received, kAbsenceTimeoutMs) == ErrorCode::kEmpty);
  CHECK(a2.rejects().foreign_session == 1);
  CHECK(b1.counters().errors == 1);
}

TEST_CASE("udp CAN bus sends only to bound ports and a late joiner hears it within the rescan") {
  // Property: /proc/net/udp names the bound ports of a range (bit per port) and not the free
  // ones; an endpoint that binds after the bus was looked up gets frames again within 20 ms.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort sender, early;
  UdpCanPort::Config only_bound = bus_config(base);
  only_bound.bound_ports_only = true;
  open_or_fail(sender, only_bound);
  open_or_fail(early, bus_config(base));
  std::uint32_t mask = 0;
  in_addr loopback{};
  REQUIRE(inet_pton(AF_INET, "127.0.0.1", &loopback) == 1);
  if (!udp_bound_ports(loopback.s_addr, base, UdpCanPort::kDefaultEndpointCount, mask)) {
    WARN("no /proc/net/udp here: every port is sent to");
    return;
  }
  CHECK(mask == 0x3U);
  REQUIRE(sender.send(classic_frame(0x301)) == ErrorCode::kOk);  // looks the bus up
  UdpCanPort late;
  open_or_fail(late, bus_config(base));
  REQUIRE(udp_bound_ports(loopback.s_addr, base, UdpCanPort::kDefaultEndpointCount, mask));
  CHECK(mask == 0x7U);
  usleep(25000);  // past the rescan period
  REQUIRE(sender.send(classic_frame(0x302)) == ErrorCode::kOk);
  CanFrame received;
  REQUIRE(receive_within(late, received, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(received.id == 0x302);
  for (const std::uint32_t id : {0x301U, 0x302U}) {
    REQUIRE(receive_within(early, received, kDeliveryTimeoutMs) == ErrorCode::kOk);
    CHECK(received.id == id);
  }
}

TEST_CASE("udp CAN port says when it holds received frames that its descriptor no longer shows") {
  // Property: frames one recvmmsg took and receive() has not handed out are holds_received()
  // (a waiter that stopped early must not poll for them), and none is lost or repeated.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort sender, receiver;
  open_or_fail(sender, bus_config(base));
  open_or_fail(receiver, bus_config(base));
  CHECK_FALSE(receiver.holds_received());
  std::array<CanFrame, 3> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i)
    frames[i] = classic_frame(static_cast<std::uint32_t>(0x300 + i));
  REQUIRE(sender.send_all(frames.data(), frames.size()) == ErrorCode::kOk);
  settle_loopback();
  CanFrame got;
  REQUIRE(receive_within(receiver, got, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(same_frame(got, frames[0]));
  CHECK(receiver.holds_received());  // the other two came in the same batch
  pollfd waiting{receiver.read_fd(), POLLIN, 0};
  CHECK(poll(&waiting, 1, 0) == 0);  // ... and the descriptor no longer announces them
  for (std::size_t i = 1; i < frames.size(); ++i) {
    REQUIRE(receiver.receive(got) == ErrorCode::kOk);
    CHECK(same_frame(got, frames[i]));
  }
  CHECK_FALSE(receiver.holds_received());
  CHECK(receiver.receive(got) == ErrorCode::kEmpty);
}

TEST_CASE("udp CAN port's receive_ready takes the waiting frames, which receive then hands out") {
  // Property: the spin's look is the receive: false on an empty socket, true once datagrams
  // wait (the descriptor then announces nothing: they were taken), receive() hands out each
  // frame once, and a foreign datagram the look took is rejected and counted, as a poll's
  // readable descriptor would have led to.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  auto config = session_config(base, 1);
  UdpCanPort sender, receiver;
  open_or_fail(sender, config);
  open_or_fail(receiver, config);
  CHECK_FALSE(receiver.receive_ready());
  const std::array<CanFrame, 2> frames{classic_frame(0x310), classic_frame(0x311)};
  REQUIRE(sender.send_all(frames.data(), frames.size()) == ErrorCode::kOk);
  settle_loopback();
  pollfd waiting{receiver.read_fd(), POLLIN, 0};
  REQUIRE(poll(&waiting, 1, kDeliveryTimeoutMs) == 1);
  CHECK(receiver.receive_ready());
  CHECK(poll(&waiting, 1, 0) == 0);
  CHECK(receiver.receive_ready());  // still true: held, not yet handed out
  CanFrame got;
  for (const CanFrame& f : frames) {
    REQUIRE(receiver.receive(got) == ErrorCode::kOk);
    CHECK(same_frame(got, f));
  }
  CHECK_FALSE(receiver.receive_ready());
  CHECK(receiver.receive(got) == ErrorCode::kEmpty);

  config.session = 2;
  UdpCanPort stranger;
  open_or_fail(stranger, config);
  REQUIRE(stranger.send(classic_frame(0x312)) == ErrorCode::kOk);
  REQUIRE(poll(&waiting, 1, kDeliveryTimeoutMs) == 1);
  CHECK(receiver.receive_ready());
  CHECK(receiver.receive(got) == ErrorCode::kEmpty);
  CHECK(receiver.rejects().foreign_session == 1);
  CHECK_FALSE(receiver.receive_ready());
}

TEST_CASE("udp CAN port on a session bus gives each peer one burst, the talkers first") {
  // Property: once a peer has sent the port a frame, a send_all of 4 frames reaches that peer (a
  // talker) and a peer that never sent (a recorder) as one burst datagram each, holding the 4 in
  // order and the same send time, within the send_all call; the talker's is sent first (it is
  // the one waiting for the frames), though it has the higher port.
  constexpr std::uint32_t kSession = 7;
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  const RawPeer listener(base);
  UdpCanPort port;
  auto config = session_config(base, kSession);
  open_or_fail(port, config);
  REQUIRE(port.bound_port() == base + 1);
  const RawPeer talker(static_cast<std::uint16_t>(base + 2));
  talker.send_to(port.bound_port(), classic_frame(0x050), kSession);
  CanFrame heard;
  REQUIRE(receive_within(port, heard, kDeliveryTimeoutMs) == ErrorCode::kOk);
  std::array<CanFrame, 4> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i)
    frames[i] = classic_frame(static_cast<std::uint32_t>(0x100 + i));
  const std::uint64_t before_ns = rt::monotonic_ns();
  REQUIRE(port.send_all(frames.data(), frames.size()) == ErrorCode::kOk);
  const std::uint64_t after_ns = rt::monotonic_ns();
  CHECK(port.counters().tx == frames.size());
  std::array<RawPeer::Datagram, 2> bursts;
  REQUIRE(talker.receive(bursts[0], kDeliveryTimeoutMs));
  REQUIRE(listener.receive(bursts[1], kDeliveryTimeoutMs));
  std::array<std::uint64_t, 2> sent_ns{};
  for (std::size_t b = 0; b < bursts.size(); ++b) {
    std::array<CanFrame, kUdpCanMaxBurstFrames> got{};
    std::size_t count = 0;
    REQUIRE(decode_udp_can_burst(bursts[b].bytes.data(), bursts[b].bytes.size(), got, count,
                                 kSession, sent_ns[b]) == DatagramVerdict::kValid);
    REQUIRE(count == frames.size());
    for (std::size_t i = 0; i < count; ++i) CHECK(same_frame(got[i], frames[i]));
  }
  CHECK(sent_ns[0] == sent_ns[1]);
  CHECK(sent_ns[0] >= before_ns);
  CHECK(sent_ns[0] <= after_ns);
  CHECK(bursts[0].stamp_ns <= bursts[1].stamp_ns);
  settle_loopback();
  RawPeer::Datagram extra;
  CHECK_FALSE(listener.receive(extra, kAbsenceTimeoutMs));
  CHECK_FALSE(talker.receive(extra, kAbsenceTimeoutMs));
}

TEST_CASE("udp CAN port stamps a burst's frames with its send time only when asked, never later") {
  // Property: with stamp_send_time a received burst's frames carry the sender's send time [us]
  // (not the later receive time); without it the receive time; a send time a little past the
  // receive time (the receive time's wall-clock error) still stamps them, one far past it (60 s:
  // a bad sender) gives the receive time; a single-frame datagram has no send time and keeps its
  // receive time.
  constexpr std::uint32_t kSession = 11;
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  const RawPeer sender(base);
  auto config = session_config(base, kSession);
  UdpCanPort plain, stamping;
  open_or_fail(plain, config);
  config.stamp_send_time = true;
  open_or_fail(stamping, config);
  const std::array<CanFrame, 2> frames{classic_frame(0x301), classic_frame(0x302)};
  const std::uint64_t sent_ns = rt::monotonic_ns() - 5000000;  // 5 ms ago
  std::array<std::uint8_t, kUdpCanMaxBurstBytes> burst{};
  const std::size_t size = encode_udp_can_burst(frames.data(), 2, burst, kSession, sent_ns);
  for (const UdpCanPort* to : {&plain, &stamping})
    sender.send_bytes(to->bound_port(), burst.data(), size);
  CanFrame a, b;
  REQUIRE(receive_within(plain, a, kDeliveryTimeoutMs) == ErrorCode::kOk);
  REQUIRE(receive_within(stamping, b, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(b.timestamp_us == sent_ns / 1000);
  CHECK(a.timestamp_us >= sent_ns / 1000 + 4000);  // received now, not 5 ms ago
  REQUIRE(stamping.receive(b) == ErrorCode::kOk);  // the burst's second frame: the same stamp
  CHECK(b.timestamp_us == sent_ns / 1000);
  const std::uint64_t soon_ns = rt::monotonic_ns() + 2000000;  // 2 ms past the receive time
  const std::size_t soon = encode_udp_can_burst(frames.data(), 1, burst, kSession, soon_ns);
  sender.send_bytes(stamping.bound_port(), burst.data(), soon);
  REQUIRE(receive_within(stamping, b, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(b.timestamp_us == soon_ns / 1000);
  const std::uint64_t future_ns = rt::monotonic_ns() + 60000000000ULL;
  const std::size_t later = encode_udp_can_burst(frames.data(), 1, burst, kSession, future_ns);
  const std::uint64_t before_us = rt::monotonic_ns() / 1000;
  sender.send_bytes(stamping.bound_port(), burst.data(), later);
  REQUIRE(receive_within(stamping, b, kDeliveryTimeoutMs) == ErrorCode::kOk);
  // (The receive time is the kernel's wall-clock stamp mapped onto CLOCK_MONOTONIC: 1 ms slack.)
  CHECK(b.timestamp_us + 1000 >= before_us);
  CHECK(b.timestamp_us <= rt::monotonic_ns() / 1000 + 1000);
  const std::uint64_t single_before_us = rt::monotonic_ns() / 1000;
  sender.send_to(stamping.bound_port(), classic_frame(0x303), kSession);
  REQUIRE(receive_within(stamping, b, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(b.id == 0x303);
  CHECK(b.timestamp_us + 1000 >= single_before_us);
  CHECK(b.timestamp_us <= rt::monotonic_ns() / 1000 + 1000);
}

TEST_CASE("udp CAN port on a plain bus sends one datagram per frame and takes no burst") {
  // Property: without a session (the ArduPilot SITL format) a listener still gets each frame as
  // its own 0x2934 datagram, in order: no bursts; a burst sent to a plain port is a bad magic.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  const RawPeer listener(base);
  UdpCanPort port;
  open_or_fail(port, bus_config(base));
  std::array<CanFrame, 3> frames{classic_frame(0x101), fd64_frame(0x102), classic_frame(0x103)};
  REQUIRE(port.send_all(frames.data(), frames.size()) == ErrorCode::kOk);
  for (const CanFrame& sent : frames) {
    RawPeer::Datagram d;
    REQUIRE(listener.receive(d, kDeliveryTimeoutMs));
    CanFrame f;
    REQUIRE(decode_udp_can_datagram(d.bytes.data(), d.bytes.size(), f) == DatagramVerdict::kValid);
    CHECK(same_frame(f, sent));
  }
  std::array<std::uint8_t, kUdpCanMaxBurstBytes> burst{};
  listener.send_bytes(port.bound_port(), burst.data(),
                      encode_udp_can_burst(frames.data(), frames.size(), burst, 1, 0));
  settle_loopback();
  CanFrame none;
  CHECK(port.receive(none) == ErrorCode::kEmpty);
  CHECK(port.rejects().bad_magic == 1);
}

TEST_CASE("udp CAN port hands out a received burst's frames one by one, in order") {
  // Property: a port that receives a burst (it never sent, so the sender treats it as a
  // listener) hands out its frames in order with one timestamp, says it holds the rest while
  // it does, and counts each frame once.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  auto config = session_config(base, 9);
  UdpCanPort sender, listener;
  open_or_fail(sender, config);
  open_or_fail(listener, config);
  std::array<CanFrame, 4> frames{classic_frame(0x201), fd64_frame(0x202), classic_frame(0x203),
                                 classic_frame(0x204)};
  REQUIRE(sender.send_all(frames.data(), frames.size()) == ErrorCode::kOk);
  CanFrame first;
  REQUIRE(receive_within(listener, first, kDeliveryTimeoutMs) == ErrorCode::kOk);
  CHECK(same_frame(first, frames[0]));
  for (std::size_t i = 1; i < frames.size(); ++i) {
    CHECK(listener.holds_received());
    CanFrame f;
    REQUIRE(listener.receive(f) == ErrorCode::kOk);
    CHECK(same_frame(f, frames[i]));
    CHECK(f.timestamp_us == first.timestamp_us);
  }
  CHECK_FALSE(listener.holds_received());
  CanFrame none;
  CHECK(listener.receive(none) == ErrorCode::kEmpty);
  CHECK(listener.counters().rx == frames.size());
  CHECK(listener.counters().errors == 0);
}
