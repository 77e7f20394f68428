#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include "frame_fixtures.hpp"
#include "hal/linux/udp_can_port.hpp"
#include "udp_test_ports.hpp"

using namespace sftc::hal;
using sftc::hal::test::classic_frame;
using sftc::hal::test::free_udp_base_port;
using sftc::hal::test::receive_within;

namespace {

constexpr int kDeliveryTimeoutMs = 2000;
constexpr std::uint32_t kChildHelloId = 0x77;
constexpr std::uint32_t kParentReplyId = 0x78;

// The child: joins the bus, announces itself, and exits 0 only if the parent's reply arrives.
[[noreturn]] void run_child(std::uint16_t base) {
  UdpCanPort child;
  UdpCanPort::Config config;
  config.base_port = base;
  std::string error;
  if (child.open(config, error) != ErrorCode::kOk) _exit(2);
  if (child.send(classic_frame(kChildHelloId)) != ErrorCode::kOk) _exit(3);
  CanFrame received;
  const bool got_reply = receive_within(child, received, kDeliveryTimeoutMs) == ErrorCode::kOk &&
                         received.id == kParentReplyId;
  _exit(got_reply ? 0 : 4);
}

}  // namespace

TEST_CASE("udp CAN bus carries frames both ways between two processes") {
  // Property: the port-range fan-out works across processes, with no broker in between.
  const std::uint16_t base = free_udp_base_port();
  REQUIRE(base != 0);
  UdpCanPort parent;
  UdpCanPort::Config config;
  config.base_port = base;
  std::string error;
  REQUIRE(parent.open(config, error) == ErrorCode::kOk);

  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) run_child(base);

  CanFrame received;
  const ErrorCode hello = receive_within(parent, received, kDeliveryTimeoutMs);
  CHECK(hello == ErrorCode::kOk);
  CHECK(received.id == kChildHelloId);
  // The child bound its port before saying hello, so the reply has somewhere to go.
  CHECK(parent.send(classic_frame(kParentReplyId)) == ErrorCode::kOk);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}
