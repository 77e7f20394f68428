// candump -L log lines (sil/candump_log.hpp), the format canplayer and python-can read.
#include <catch2/catch.hpp>

#include <sstream>

#include "sil/candump_log.hpp"

namespace {
using sftc::hal::CanFrame;
using sftc::sil::format_candump_line;
using sftc::sil::LoggedFrame;
using sftc::sil::parse_candump_line;

CanFrame classic(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}
}  // namespace

// Property: a classic standard frame is written as can-utils writes it: 10.6 timestamp, 3-digit id.
TEST_CASE("candump line of a classic frame matches the can-utils format", "[candump]") {
  CHECK(format_candump_line(1000250, "vcan0", classic(0x123, {0x00, 0x11, 0xAA, 0xBB})) ==
        "(0000000001.000250) vcan0 123#0011AABB");
}

// Property: extended ids use 8 digits, FD frames the '##' form with the BRS flag nibble.
TEST_CASE("candump line of an extended FD frame uses 8 digits and the ## form", "[candump]") {
  CanFrame f = classic(0x1ABCDEF, {});
  f.extended = true;
  f.fd = true;
  f.brs = true;
  for (int i = 0; i < 12; ++i) f.data[f.len++] = static_cast<std::uint8_t>(i);
  CHECK(format_candump_line(5, "can1", f) ==
        "(0000000000.000005) can1 01ABCDEF##1000102030405060708090A0B");
}

// Property: every frame the writer produces reads back identically (id, flags, data, time).
TEST_CASE("candump lines round-trip through the parser", "[candump]") {
  CanFrame fd = classic(0x7FF, {});
  fd.fd = true;
  for (int i = 0; i < 64; ++i) fd.data[fd.len++] = static_cast<std::uint8_t>(255 - i);
  for (const CanFrame& f : {classic(0x000, {}), classic(0x10, {1, 2, 3, 4, 5, 6, 7, 8}), fd}) {
    LoggedFrame back;
    REQUIRE(parse_candump_line(format_candump_line(123456789, "vcan0", f), back).empty());
    CHECK(back.time_us() == 123456789U);
    CHECK(back.iface == "vcan0");
    CHECK(back.frame.id == f.id);
    CHECK(back.frame.fd == f.fd);
    CHECK(back.frame.len == f.len);
    CHECK(back.frame.data == f.data);
  }
}

// Property: malformed lines are rejected with a reason, and the reader names file and line.
TEST_CASE("candump reader rejects malformed lines naming file and line", "[candump]") {
  LoggedFrame f;
  CHECK(parse_candump_line("(1.000000) vcan0 12#00", f) ==
        "id '12' must be 3 (standard) or 8 (extended) hex digits");
  CHECK(parse_candump_line("(1.000000) vcan0 123#001", f) == "data '001' has an odd number of hex digits");
  CHECK(parse_candump_line("(1.000000) vcan0 123#001122334455667788", f) ==
        "payload of 9 bytes is not a valid classic CAN length");
  CHECK(parse_candump_line("(1.0) vcan0 123#00", f) == "timestamp '1.0' needs 6 or 9 fractional digits, has 1");
  // Error frames (CAN_ERR_FLAG in an 8-digit id) are read; tests/replay has every form.
  CHECK(parse_candump_line("(1.000000) vcan0 20000080#0000000000000000", f).empty());
  CHECK(f.frame.error);
  std::istringstream log("# comment\n(1.000000) vcan0 123#00\n(2.000000) vcan0 XYZ#00\n");
  std::vector<LoggedFrame> frames;
  std::string error;
  CHECK_FALSE(sftc::sil::read_candump_log(log, "bus.log", frames, error));
  CHECK(error == "bus.log:3: id 'XYZ' is not hexadecimal");
  CHECK(frames.size() == 1);
}
