#include <catch2/catch.hpp>

#include "frame_fixtures.hpp"
#include "hal/inmemory/in_memory_bus.hpp"
#include "hal/inmemory/stepped_clock.hpp"
#include "hal/linux/bus_factory.hpp"

using namespace sftc::hal;
using sftc::hal::SteppedClock;
using sftc::hal::test::classic_frame;

TEST_CASE("bus argument: an interface name selects SocketCAN") {
  // Property: any plausible Linux interface name is a SocketCAN bus.
  std::string error;
  for (const char* name : {"vcan0", "can1", "slcan_0", "vcan-test"}) {
    const auto bus = parse_bus_argument(name, error);
    REQUIRE(bus.has_value());
    CHECK(bus->kind == BusKind::kSocketCan);
    CHECK(bus->interface_name == name);
  }
}

TEST_CASE("bus argument: udp:PORT selects the loopback transport with base port PORT") {
  // Property: the number after "udp:" is the first port of the bus range.
  std::string error;
  const auto bus = parse_bus_argument("udp:47000", error);
  REQUIRE(bus.has_value());
  CHECK(bus->kind == BusKind::kUdpLoopback);
  CHECK(bus->udp_base_port == 47000);
}

TEST_CASE("bus argument: inproc selects the in-memory bus") {
  // Property: "inproc" is its own kind, not an interface called inproc.
  std::string error;
  const auto bus = parse_bus_argument("inproc", error);
  REQUIRE(bus.has_value());
  CHECK(bus->kind == BusKind::kInProcess);
}

TEST_CASE("bus argument: malformed text is refused with the accepted forms") {
  // Property: no guessing; each bad form yields nullopt and an explanation.
  std::string error;
  for (const char* bad : {"", "udp:", "udp:abc", "udp:0", "udp:65535", "udp:47000x", "tcp:1",
                          "vcan0 ", "averyveryverylongname0"}) {
    INFO("argument '" << bad << "'");
    error.clear();
    CHECK_FALSE(parse_bus_argument(bad, error).has_value());
    CHECK_FALSE(error.empty());
  }
  parse_bus_argument("tcp:1", error);
  CHECK_THAT(error, Catch::Contains("udp:PORT"));
}

TEST_CASE("bus factory opens inproc ports on the given in-memory bus") {
  // Property: two ports from the factory share the bus and see each other's frames.
  SteppedClock clock;
  InMemoryBus in_memory(clock);
  BusPortOptions options;
  options.in_process_bus = &in_memory;
  std::string error;
  const auto bus = parse_bus_argument("inproc", error);
  REQUIRE(bus.has_value());
  auto plant = open_bus_port(*bus, options, error);
  auto ecu = open_bus_port(*bus, options, error);
  REQUIRE(plant);
  REQUIRE(ecu);
  REQUIRE(plant->send(classic_frame(0x55)) == ErrorCode::kOk);
  CanFrame received;
  CHECK(ecu->receive(received) == ErrorCode::kOk);
  CHECK(received.id == 0x55);
}

TEST_CASE("bus factory explains why an inproc or SocketCAN port cannot open") {
  // Property: failures come back as nullptr plus text, never as an exception or abort.
  std::string error;
  BusArgument inproc;
  inproc.kind = BusKind::kInProcess;
  CHECK(open_bus_port(inproc, BusPortOptions{}, error) == nullptr);
  CHECK_THAT(error, Catch::Contains("inproc"));
  BusArgument missing;
  missing.kind = BusKind::kSocketCan;
  missing.interface_name = "sftcnone0";
  error.clear();
  CHECK(open_bus_port(missing, BusPortOptions{}, error) == nullptr);
  CHECK_THAT(error, Catch::Contains("sftcnone0"));
}
