// SocketCAN check on a real (v)CAN interface: fan-out and own-message semantics, FD when the
// interface allows it, kernel timestamps. Catch2 v2 cannot skip, so this is a plain program that
// exits 77 (ctest SKIP_RETURN_CODE) where the kernel has no AF_CAN or the interface is missing.
// Usage: sftc_socketcan_loopback_check [IFACE]   (default vcan0)
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "frame_fixtures.hpp"
#include "hal/linux/socketcan_port.hpp"

using namespace sftc::hal;

namespace {

constexpr int kSkip = 77;
constexpr int kDeliveryTimeoutMs = 1000;

ErrorCode receive_within(PollableCanPort& port, CanFrame& frame, int timeout_ms) {
  pollfd waiting{port.read_fd(), POLLIN, 0};
  poll(&waiting, 1, timeout_ms);
  return port.receive(frame);
}

int fail(const char* what) {
  std::fprintf(stderr, "FAIL: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string iface = argc > 1 ? argv[1] : "vcan0";
  const int probe = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    std::printf("SKIP: socket(AF_CAN) failed (%s): this kernel has no SocketCAN\n",
                std::strerror(errno));
    return kSkip;
  }
  close(probe);
  if (if_nametoindex(iface.c_str()) == 0) {
    std::printf("SKIP: no interface %s (ip link add dev %s type vcan)\n", iface.c_str(),
                iface.c_str());
    return kSkip;
  }

  SocketCanPort sender;
  SocketCanPort echoing;
  std::string error;
  if (sender.open({iface, false}, error) != ErrorCode::kOk) return fail(error.c_str());
  if (echoing.open({iface, true}, error) != ErrorCode::kOk) return fail(error.c_str());

  CanFrame received;
  const CanFrame classic = sftc::hal::test::classic_frame(0x123);
  if (sender.send(classic) != ErrorCode::kOk) return fail("classic send");
  if (receive_within(echoing, received, kDeliveryTimeoutMs) != ErrorCode::kOk ||
      !sftc::hal::test::same_frame(received, classic)) {
    return fail("other socket did not receive the classic frame");
  }
  if (received.timestamp_us == 0) return fail("no receive timestamp");
  if (receive_within(sender, received, 50) != ErrorCode::kEmpty) {
    return fail("sender received its own frame without RECV_OWN_MSGS");
  }
  if (echoing.send(sftc::hal::test::classic_frame(0x124)) != ErrorCode::kOk) {
    return fail("echo send");
  }
  if (receive_within(echoing, received, kDeliveryTimeoutMs) != ErrorCode::kOk ||
      received.id != 0x124) {
    return fail("RECV_OWN_MSGS socket did not get its own frame back");
  }
  if (receive_within(sender, received, kDeliveryTimeoutMs) != ErrorCode::kOk ||
      received.id != 0x124) {
    return fail("sender did not receive the other socket's frame");
  }
  if (sender.fd_capable()) {
    const CanFrame fd = sftc::hal::test::fd64_frame(0x1ABCDE);
    if (sender.send(fd) != ErrorCode::kOk) return fail("FD send");
    if (receive_within(echoing, received, kDeliveryTimeoutMs) != ErrorCode::kOk ||
        !sftc::hal::test::same_frame(received, fd)) {
      return fail("FD 64-byte frame did not round-trip");
    }
  } else {
    std::printf("note: %s is not FD-capable (mtu 16); FD round trip not checked\n", iface.c_str());
  }
  std::printf("PASS: SocketCAN semantics on %s\n", iface.c_str());
  return 0;
}
