#include <catch2/catch.hpp>

#include "frame_fixtures.hpp"
#include "hal/inmemory/in_memory_bus.hpp"
#include "hal/inmemory/stepped_clock.hpp"

using namespace sftc::hal;
using sftc::hal::SteppedClock;
using sftc::hal::test::classic_frame;
using sftc::hal::test::fd64_frame;
using sftc::hal::test::same_frame;

TEST_CASE("in-memory bus delivers a frame to every other endpoint, not the sender") {
  // Property: SocketCAN fan-out with CAN_RAW_RECV_OWN_MSGS off.
  SteppedClock clock;
  InMemoryBus bus(clock);
  CanPort& sender = *bus.attach(false);
  CanPort& first = *bus.attach(false);
  CanPort& second = *bus.attach(false);
  const CanFrame sent = classic_frame(0x123);
  REQUIRE(sender.send(sent) == ErrorCode::kOk);
  CanFrame received;
  REQUIRE(first.receive(received) == ErrorCode::kOk);
  CHECK(same_frame(received, sent));
  REQUIRE(second.receive(received) == ErrorCode::kOk);
  CHECK(same_frame(received, sent));
  CHECK(sender.receive(received) == ErrorCode::kEmpty);
  CHECK(sender.counters().tx == 1);
  CHECK(first.counters().rx == 1);
}

TEST_CASE("in-memory bus returns own frames only to an endpoint that asked for them") {
  // Property: CAN_RAW_RECV_OWN_MSGS semantics per endpoint.
  SteppedClock clock;
  InMemoryBus bus(clock);
  CanPort& echoing = *bus.attach(true);
  CanPort& other = *bus.attach(false);
  CanFrame received;
  REQUIRE(echoing.send(classic_frame(0x10)) == ErrorCode::kOk);
  CHECK(echoing.receive(received) == ErrorCode::kOk);
  REQUIRE(other.send(classic_frame(0x11)) == ErrorCode::kOk);
  CHECK(other.receive(received) == ErrorCode::kOk);  // echoing's frame, not its own
  CHECK(received.id == 0x10);
  CHECK(other.receive(received) == ErrorCode::kEmpty);
}

TEST_CASE("in-memory bus stamps frames with the injected clock at send time") {
  // Property: timestamp_us = clock.now_us() when the frame was sent (zero-latency bus).
  constexpr std::uint64_t kSendTimeUs = 1234567;
  SteppedClock clock;
  InMemoryBus bus(clock);
  CanPort& sender = *bus.attach(false);
  CanPort& receiver = *bus.attach(false);
  clock.set(kSendTimeUs);
  REQUIRE(sender.send(classic_frame(0x20)) == ErrorCode::kOk);
  clock.set(kSendTimeUs + 500);
  CanFrame received;
  REQUIRE(receiver.receive(received) == ErrorCode::kOk);
  CHECK(received.timestamp_us == kSendTimeUs);
}

TEST_CASE("in-memory bus counts receive-queue overflow instead of dropping silently") {
  // Property: beyond kRxQueueDepth unread frames each further frame adds one to rx_dropped,
  // and the queued ones come out oldest first.
  constexpr std::size_t kExtraFrames = 3;
  SteppedClock clock;
  InMemoryBus bus(clock);
  CanPort& sender = *bus.attach(false);
  CanPort& slow_reader = *bus.attach(false);
  for (std::size_t i = 0; i < InMemoryBus::kRxQueueDepth + kExtraFrames; ++i) {
    REQUIRE(sender.send(classic_frame(static_cast<std::uint32_t>(i))) == ErrorCode::kOk);
  }
  CHECK(slow_reader.counters().rx_dropped == kExtraFrames);
  CanFrame received;
  REQUIRE(slow_reader.receive(received) == ErrorCode::kOk);
  CHECK(received.id == 0);
}

TEST_CASE("in-memory bus carries a 64-byte FD frame with BRS and extended id unchanged") {
  // Property: FD round trip keeps every payload byte and flag.
  SteppedClock clock;
  InMemoryBus bus(clock);
  CanPort& sender = *bus.attach(false);
  CanPort& receiver = *bus.attach(false);
  const CanFrame sent = fd64_frame(0x1ABCDEF0);
  REQUIRE(sender.send(sent) == ErrorCode::kOk);
  CanFrame received;
  REQUIRE(receiver.receive(received) == ErrorCode::kOk);
  CHECK(same_frame(received, sent));
}

TEST_CASE("in-memory bus refuses invalid frames and sends while bus-off") {
  // Property: frame_is_valid gates every send; an injected bus-off blocks transmission.
  SteppedClock clock;
  InMemoryBus bus(clock);
  CanPort& sender = *bus.attach(false);
  CanFrame too_long = classic_frame(0x30);
  too_long.len = 9;
  CHECK(sender.send(too_long) == ErrorCode::kInvalidFrame);
  bus.set_bus_state(BusState::kBusOff);
  CHECK(sender.state() == BusState::kBusOff);
  CHECK(sender.send(classic_frame(0x30)) == ErrorCode::kBusOff);
  CHECK(sender.counters().tx == 0);
}

TEST_CASE("in-memory bus refuses endpoints beyond its fixed capacity") {
  // Property: attach() returns nullptr once kMaxEndpoints are attached (no allocation).
  SteppedClock clock;
  InMemoryBus bus(clock);
  for (std::size_t i = 0; i < InMemoryBus::kMaxEndpoints; ++i)
    REQUIRE(bus.attach(false) != nullptr);
  CHECK(bus.attach(false) == nullptr);
}
