// The fault injector of sftc-can-proxy: each kind does exactly what its name says to the frames
// in its index range, and nothing to the others; rules parse with exact errors.
#include <catch2/catch.hpp>

#include "app/frame_builder.hpp"
#include "bus/fault_injection.hpp"
#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"
#include "protocol/suspension_dbc.hpp"

using namespace sftc;

namespace {
hal::CanFrame sensors(std::uint8_t counter, float pressure_pa = 1e6F) {
  hal::CanFrame f = app::frame_for(protocol::dbc::kSensors);
  protocol::SensorFrame s;
  s.pressure_pa = {pressure_pa, pressure_pa, pressure_pa, pressure_pa};
  protocol::encode(s, counter, f.data.data(), f.data.size());
  return f;
}
std::vector<hal::CanFrame> run(const std::string& rule, int frames) {
  std::string error;
  const auto r = sil::parse_fault_rule(rule, error);
  REQUIRE(r);
  sil::FaultInjector inj({*r});
  std::vector<hal::CanFrame> out;
  for (int i = 0; i < frames; ++i) inj.process(sensors(static_cast<std::uint8_t>(i & 15)), out);
  return out;
}
protocol::CodecStatus decode(const hal::CanFrame& f, std::uint8_t& alive) {
  protocol::SensorFrame s;
  return protocol::decode(f.data.data(), f.len, s, alive);
}
}  // namespace

TEST_CASE("drop removes exactly the frames in its range", "[fault-injection]") {
  // Property: 10 frames, drop@3-5 → 7 out, counters 0,1,2,6,7,8,9.
  const auto out = run("drop:sensors@3-5", 10);
  REQUIRE(out.size() == 7);
  std::uint8_t alive = 0;
  std::vector<int> counters;
  for (const auto& f : out) {
    REQUIRE(decode(f, alive) == protocol::CodecStatus::kOk);
    counters.push_back(alive);
  }
  CHECK(counters == std::vector<int>{0, 1, 2, 6, 7, 8, 9});
}

TEST_CASE("crc leaves a frame whose CRC no longer matches", "[fault-injection]") {
  // Property: only the targeted frame fails its CRC check.
  const auto out = run("crc:SENSORS@2", 4);
  REQUIRE(out.size() == 4);
  for (int i = 0; i < 4; ++i) {
    const bool ok =
        protocol::e2e_crc_matches(protocol::dbc::kSensors.data_id, out[i].data.data(), out[i].len);
    CHECK(ok == (i != 2));
  }
}

TEST_CASE("repeat resends the previous frame; jump advances the counter by 5 with a valid CRC",
          "[fault-injection]") {
  // Property: repeat@2 → frame 2 carries counter 1 again; jump@2 → counter 7, CRC good.
  std::uint8_t alive = 0;
  auto out = run("repeat:sensors@2", 3);
  REQUIRE(decode(out[2], alive) == protocol::CodecStatus::kOk);
  CHECK(alive == 1);
  out = run("jump:sensors@2", 3);
  REQUIRE(decode(out[2], alive) == protocol::CodecStatus::kOk);
  CHECK(alive == 7);
}

TEST_CASE("range pushes a sensor value past its DBC range and keeps the CRC valid",
          "[fault-injection]") {
  // Property: the decoder reports out-of-range (not a CRC error) for the targeted frame.
  const auto out = run("range:sensors@1", 2);
  std::uint8_t alive = 0;
  CHECK(decode(out[0], alive) == protocol::CodecStatus::kOk);
  CHECK(protocol::e2e_crc_matches(protocol::dbc::kSensors.data_id, out[1].data.data(), out[1].len));
  CHECK(decode(out[1], alive) == protocol::CodecStatus::kOutOfRange);
}

TEST_CASE("delay sends a frame after its successor", "[fault-injection]") {
  // Property: delay@1 on 3 frames → counters 0, 2, 1.
  const auto out = run("delay:sensors@1", 3);
  REQUIRE(out.size() == 3);
  std::vector<int> counters;
  std::uint8_t alive = 0;
  for (const auto& f : out) {
    decode(f, alive);
    counters.push_back(alive);
  }
  CHECK(counters == std::vector<int>{0, 2, 1});
}

TEST_CASE("Fault rules with mistakes are refused with the expected form", "[fault-injection]") {
  // Property: unknown kind, unknown message, bad range each get their own message.
  std::string e;
  CHECK_FALSE(sil::parse_fault_rule("flip:sensors@1", e));
  CHECK(e ==
        "'flip:sensors@1': unknown fault kind 'flip'; expected drop, crc, repeat, jump, range or "
        "delay");
  CHECK_FALSE(sil::parse_fault_rule("drop:wheel@1", e));
  CHECK(e.find("unknown message 'wheel'") != std::string::npos);
  CHECK_FALSE(sil::parse_fault_rule("drop:sensors@9-3", e));
  CHECK(e.find("bad frame range '9-3'") != std::string::npos);
  CHECK_FALSE(sil::parse_fault_rule("range:sync@1", e));
  CHECK(e.find("range faults apply to sensors or command only") != std::string::npos);
  const auto r = sil::parse_fault_rule("drop:command@1000-end", e);
  REQUIRE(r);
  CHECK(r->can_id == protocol::dbc::kValveCommand.can_id);
  CHECK(r->first == 1000);
}
