// decode (CSV through the DBC) and play's schedule and id filters (sil/replay).
#include <catch2/catch.hpp>

#include <sstream>

#include "canlog/candump_log.hpp"
#include "replay/decode.hpp"
#include "replay/play.hpp"

using namespace sftc;

namespace {

std::vector<sil::LoggedFrame> frames(const std::string& text) {
  std::istringstream in(text);
  std::vector<sil::LoggedFrame> out;
  std::string error;
  REQUIRE(sil::read_candump_log(in, "t.log", out, error));
  return out;
}

sil::Dbc small_dbc() {
  std::istringstream in(
      "BO_ 256 A: 2 X\n SG_ A_Lo : 0|8@1+ (0.5,0) [0|127.5] \"\" Y\n SG_ Shared : 8|8@1- (1,-1) "
      "[-129|126] \"\" Y\n"
      "BO_ 512 B: 1 X\n SG_ Shared : 0|8@1+ (1,0) [0|255] \"\" Y\n");
  sil::Dbc dbc;
  REQUIRE(sil::parse_dbc(in, "small.dbc", dbc).empty());
  return dbc;
}

const char* const kLog =
    "(10.000000) vcan0 100#0AFF\n"
    "(10.000500) vcan0 200#07\n"
    "(10.001000) vcan0 300#00\n"
    "(10.001500) vcan0 100#01\n"
    "(10.002000) vcan0 20000080#\n";

}  // namespace

// Property: wide CSV, one row per decoded frame, empty cells for the other message's signals;
// names made unique with MESSAGE.SIGNAL; what was not decoded is counted.
TEST_CASE("decode: wide CSV", "[replay][decode]") {
  std::ostringstream csv;
  const auto stats = replay::decode_log(frames(kLog), small_dbc(), {}, csv);
  CHECK(csv.str() ==
        "t,A_Lo,A.Shared,B.Shared\n"
        "0.000000,5,-2,\n"
        "0.000500,,,7\n");
  CHECK(stats.decoded == 2);
  CHECK(stats.not_in_dbc == 1);
  CHECK(stats.too_short == 1);
  CHECK(stats.error_or_remote == 1);
  CHECK(replay::describe_skipped(stats) ==
        "1 frames with ids not in the DBC (0x300: 1); 1 frames shorter than their DBC message; 1 "
        "error/remote frames");
}

// Property: long CSV, t,id,message,signal,value with the DBC's names; absolute time on request.
TEST_CASE("decode: long CSV", "[replay][decode]") {
  std::ostringstream csv;
  replay::DecodeOptions o;
  o.format = replay::CsvFormat::kLong;
  o.absolute_time = true;
  replay::decode_log(frames(kLog), small_dbc(), o, csv);
  CHECK(csv.str() ==
        "t,id,message,signal,value\n"
        "10.000000,0x100,A,A_Lo,5\n"
        "10.000000,0x100,A,Shared,-2\n"
        "10.000500,0x200,B,Shared,7\n");
}

// Property: values print in the shortest form that reads back exactly.
TEST_CASE("decode: value formatting", "[replay][decode]") {
  CHECK(replay::format_value(640.0 * 3) == "1920");
  CHECK(replay::format_value(0.25) == "0.25");
  CHECK(replay::format_value(-0.0) == "0");
  CHECK(std::stod(replay::format_value(4e-6 * 12345)) == 4e-6 * 12345);
}

// Property: id lists with masks, as candump's filters; exact errors.
namespace {
// A multiplexed message as vehicle DBCs have them: the switch in byte 0, two pages of signals
// sharing byte 1, one signal in every frame; Mode has a value table.
sil::Dbc mux_dbc() {
  std::istringstream in(
      "BO_ 1024 Page: 3 X\n"
      " SG_ Sel M : 0|8@1+ (1,0) [0|255] \"\" Y\n"
      " SG_ Temp m0 : 8|8@1+ (1,-40) [-40|215] \"degC\" Y\n"
      " SG_ Mode m1 : 8|8@1+ (1,0) [0|255] \"\" Y\n"
      " SG_ Always : 16|8@1+ (1,0) [0|255] \"\" Y\n"
      "VAL_ 1024 Mode 0 \"Off\" 1 \"Eco, quiet\" 2 \"Sport\" ;\n");
  sil::Dbc dbc;
  REQUIRE(sil::parse_dbc(in, "mux.dbc", dbc).empty());
  return dbc;
}
const char* const kMuxLog =
    "(1.000000) vcan0 400#003C07\n"   // page 0: Temp 20 degC
    "(1.001000) vcan0 400#010108\n"   // page 1: Mode 1 "Eco, quiet"
    "(1.002000) vcan0 400#010509\n"   // page 1: Mode 5, no name
    "(1.003000) vcan0 400#07FF0A\n";  // page 7: neither
}  // namespace

// Property: an mN signal is decoded only in frames whose multiplexer is N (wide: empty cell).
TEST_CASE("decode: simple multiplexing, wide", "[replay][decode]") {
  std::ostringstream csv;
  replay::decode_log(frames(kMuxLog), mux_dbc(), {}, csv);
  CHECK(csv.str() ==
        "t,Sel,Temp,Mode,Always\n"
        "0.000000,0,20,,7\n"
        "0.001000,1,,1,8\n"
        "0.002000,1,,5,9\n"
        "0.003000,7,,,10\n");
}

// Property: long CSV has a row only for the signals the frame carries; --choices names values
// that have a VAL_ name (CSV-quoted) and leaves the others numbers.
TEST_CASE("decode: multiplexing in long CSV, choices by name", "[replay][decode]") {
  std::ostringstream csv;
  replay::DecodeOptions o;
  o.format = replay::CsvFormat::kLong;
  o.choices = true;
  replay::decode_log(frames(kMuxLog), mux_dbc(), o, csv);
  CHECK(csv.str() ==
        "t,id,message,signal,value\n"
        "0.000000,0x400,Page,Sel,0\n"
        "0.000000,0x400,Page,Temp,20\n"
        "0.000000,0x400,Page,Always,7\n"
        "0.001000,0x400,Page,Sel,1\n"
        "0.001000,0x400,Page,Mode,\"Eco, quiet\"\n"
        "0.001000,0x400,Page,Always,8\n"
        "0.002000,0x400,Page,Sel,1\n"
        "0.002000,0x400,Page,Mode,5\n"
        "0.002000,0x400,Page,Always,9\n"
        "0.003000,0x400,Page,Sel,7\n"
        "0.003000,0x400,Page,Always,10\n");
}

TEST_CASE("play: id filters", "[replay][play]") {
  std::vector<replay::IdMatch> m;
  REQUIRE(replay::parse_id_list("100,0x110,300:7F0", m).empty());
  REQUIRE(m.size() == 3);
  CHECK(m[1].id == 0x110);
  CHECK(m[2].mask == 0x7F0);
  CHECK(replay::parse_id_list("10G", m) ==
        "'10G' is not a hex id or ID:MASK (e.g. 100, 0x110, 100:7F0)");
  CHECK(replay::parse_id_list("100,", m) ==
        "'' is not a hex id or ID:MASK (e.g. 100, 0x110, 100:7F0)");
  replay::IdFilter f;
  REQUIRE(replay::parse_id_list("300:7F0", f.include).empty());
  REQUIRE(replay::parse_id_list("30F", f.exclude).empty());
  hal::CanFrame c;
  c.id = 0x305;
  CHECK(f.passes(c));
  c.id = 0x30F;
  CHECK_FALSE(f.passes(c));
  c.id = 0x100;
  CHECK_FALSE(f.passes(c));
}

// Property: offsets are log time since the first frame; --skip-gaps cuts long gaps; filters,
// maps and unsendable frames are counted; a loop lasts the span plus the loop gap.
TEST_CASE("play: schedule", "[replay][play]") {
  const auto log = frames(
      "(1.000000) a 100#01\n"
      "(1.001000) b 200#02\n"
      "(3.001000) a 100#03\n"
      "(3.001500) c 300#R\n"
      "(3.002000) c 300#04\n"
      "(2.000000) a 110#05\n");
  replay::PlayOptions o;
  o.bus = "udp:47000";
  auto s = replay::build_schedule(log, o);
  REQUIRE(s.frames.size() == 5);
  CHECK(s.buses == std::vector<std::string>{"udp:47000"});
  CHECK(s.frames[0].offset_ns == 0);
  CHECK(s.frames[1].offset_ns == 1000000);
  CHECK(s.frames[2].offset_ns == 2001000000);
  CHECK(s.frames[3].offset_ns == 2002000000);
  CHECK(s.frames[4].offset_ns == 2002000000);  // a step back in log time plays at once
  CHECK(s.not_sendable == 1);
  CHECK(s.loop_length_ns == 2002000000);

  o.skip_gaps_s = 0.01;
  o.loop_gap_s = 0.5;
  s = replay::build_schedule(log, o);
  CHECK(s.frames[2].offset_ns == 11000000);
  CHECK(s.loop_length_ns == 12000000 + 500000000);

  o = {};
  o.map["a"] = "vcan1";
  o.map["c"] = "udp:47000";
  REQUIRE(replay::parse_id_list("110", o.filter.exclude).empty());
  s = replay::build_schedule(log, o);
  REQUIRE(s.frames.size() == 3);
  CHECK(s.buses == std::vector<std::string>{"vcan1", "udp:47000"});
  CHECK(s.frames[2].target == 1);
  CHECK(s.unmapped == 1);
  CHECK(s.unmapped_ifaces.at("b") == 1);
  CHECK(s.filtered == 1);
}
