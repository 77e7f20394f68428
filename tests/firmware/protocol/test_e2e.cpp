// E2E protection (protocol/e2e.hpp): CRC over data ID + payload, alive-counter supervision.
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>

#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"

namespace {

using sftc::protocol::E2eChecker;
using sftc::protocol::E2eConfig;
using sftc::protocol::E2eStatus;
namespace dbc = sftc::protocol::dbc;

constexpr std::uint16_t kDataId = dbc::kValveCommand.data_id;
constexpr std::uint8_t kLength = dbc::kValveCommand.length_bytes;
constexpr std::uint16_t kOtherDataId = dbc::kSensors.data_id;

using Frame = std::array<std::uint8_t, kLength>;

Frame protected_frame(std::uint8_t alive) {
  Frame frame{0x00, 0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66};
  REQUIRE(sftc::protocol::e2e_protect(kDataId, alive, frame.data(), frame.size()));
  return frame;
}

E2eChecker checker(std::uint8_t max_delta_counter = 1) {
  return E2eChecker(E2eConfig{kDataId, kLength, max_delta_counter});
}

}  // namespace

TEST_CASE("E2E: the first intact frame is accepted as initial") {
  // Property: with no history a good frame is usable (kInitial counts as accepted).
  E2eChecker rx = checker();
  const Frame frame = protected_frame(7);
  const E2eStatus status = rx.check(frame.data(), frame.size());
  CHECK(status == E2eStatus::kInitial);
  CHECK(sftc::protocol::e2e_accepted(status));
}

TEST_CASE("E2E: consecutive counters are ok") {
  // Property: counter + 1 per frame, CRC intact → kOk.
  E2eChecker rx = checker();
  for (std::uint8_t alive = 0; alive < 5; ++alive) {
    const Frame frame = protected_frame(alive);
    const E2eStatus status = rx.check(frame.data(), frame.size());
    CHECK(status == (alive == 0 ? E2eStatus::kInitial : E2eStatus::kOk));
  }
}

TEST_CASE("E2E: the counter wraps from 15 to 0 without error") {
  // Property: the alive counter is modulo 16; 14, 15, 0, 1 is a clean sequence.
  E2eChecker rx = checker();
  for (const std::uint8_t alive : std::array<std::uint8_t, 4>{14, 15, 0, 1}) {
    const Frame frame = protected_frame(alive);
    const E2eStatus status = rx.check(frame.data(), frame.size());
    CHECK(sftc::protocol::e2e_accepted(status));
    if (alive != 14) CHECK(status == E2eStatus::kOk);
  }
}

TEST_CASE("E2E: a corrupted payload byte fails the CRC") {
  // Property: any single-byte change (here one bit of byte 5) is caught as kBadCrc, as is a
  // changed CRC byte itself.
  E2eChecker rx = checker();
  Frame frame = protected_frame(3);
  frame[5] ^= 0x10U;
  CHECK(rx.check(frame.data(), frame.size()) == E2eStatus::kBadCrc);
  Frame bad_crc = protected_frame(3);
  bad_crc[0] ^= 0x01U;
  CHECK(rx.check(bad_crc.data(), bad_crc.size()) == E2eStatus::kBadCrc);
}

TEST_CASE("E2E: a frame checked against another frame's data ID fails the CRC") {
  // Property: the data ID enters the CRC, so a frame delivered under the wrong id is rejected
  // even though its own bytes are intact.
  const Frame frame = protected_frame(3);
  E2eChecker rx(E2eConfig{kOtherDataId, kLength, 1});
  CHECK(rx.check(frame.data(), frame.size()) == E2eStatus::kBadCrc);
}

TEST_CASE("E2E: a repeated counter is reported as repeated") {
  // Property: the same counter twice = stale or duplicated data, not new data.
  E2eChecker rx = checker();
  const Frame frame = protected_frame(9);
  REQUIRE(rx.check(frame.data(), frame.size()) == E2eStatus::kInitial);
  const E2eStatus status = rx.check(frame.data(), frame.size());
  CHECK(status == E2eStatus::kRepeated);
  CHECK_FALSE(sftc::protocol::e2e_accepted(status));
}

TEST_CASE("E2E: a counter jump beyond the allowed delta is a wrong sequence") {
  // Property: with max delta 1, 4 → 6 (one frame lost) is kWrongSequence; the checker then
  // resynchronises, so 7 is ok again.
  E2eChecker rx = checker(1);
  const Frame first = protected_frame(4);
  const Frame jumped = protected_frame(6);
  const Frame next = protected_frame(7);
  REQUIRE(rx.check(first.data(), first.size()) == E2eStatus::kInitial);
  CHECK(rx.check(jumped.data(), jumped.size()) == E2eStatus::kWrongSequence);
  CHECK(rx.check(next.data(), next.size()) == E2eStatus::kOk);
}

TEST_CASE("E2E: a jump within the configured delta is ok with frames lost") {
  // Property: max delta 3 accepts 4 → 7 as kOkSomeLost but still rejects 7 → 11.
  E2eChecker rx = checker(3);
  const Frame first = protected_frame(4);
  const Frame lost_two = protected_frame(7);
  const Frame lost_three = protected_frame(11);
  REQUIRE(rx.check(first.data(), first.size()) == E2eStatus::kInitial);
  CHECK(rx.check(lost_two.data(), lost_two.size()) == E2eStatus::kOkSomeLost);
  CHECK(rx.check(lost_three.data(), lost_three.size()) == E2eStatus::kWrongSequence);
}

TEST_CASE("E2E: a frame of the wrong length is rejected before its CRC is read") {
  // Property: truncated frames are kBadLength, not kBadCrc.
  E2eChecker rx = checker();
  const Frame frame = protected_frame(1);
  CHECK(rx.check(frame.data(), frame.size() - 1U) == E2eStatus::kBadLength);
}

TEST_CASE("decoding a corrupted or misaddressed frame reports bad_crc") {
  // Property: the frame codec applies the same CRC check: corrupted byte or wrong frame type
  // (the sensor decoder fed a command frame of padded length) → kBadCrc, values untouched.
  sftc::protocol::ValveCommandFrame command;
  command.spool_cmd_m = {0.001F, -0.002F, 0.003F, -0.004F};
  std::uint8_t payload[dbc::kValveCommand.length_bytes] = {};
  REQUIRE(sftc::protocol::encode(command, 2, payload) == sftc::protocol::CodecStatus::kOk);
  payload[3] ^= 0x80U;
  sftc::protocol::ValveCommandFrame decoded;
  std::uint8_t alive = 0xFF;
  CHECK(sftc::protocol::decode(payload, sizeof payload, decoded, alive) ==
        sftc::protocol::CodecStatus::kBadCrc);
  CHECK(alive == 0xFF);
  CHECK(decoded.spool_cmd_m[0] == 0.0F);

  std::uint8_t sensors_sized[dbc::kSensors.length_bytes] = {};
  REQUIRE(sftc::protocol::encode(command, 2, payload) == sftc::protocol::CodecStatus::kOk);
  for (std::size_t i = 0; i < sizeof payload; ++i) sensors_sized[i] = payload[i];
  sftc::protocol::SensorFrame sensors;
  CHECK(sftc::protocol::decode(sensors_sized, sizeof sensors_sized, sensors, alive) ==
        sftc::protocol::CodecStatus::kBadCrc);
}
