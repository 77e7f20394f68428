// The candump -L reader and writer (canlog/candump_log.hpp), the format canplayer and python-can
// read: every form can-utils and python-can write, and the exact reason for every malformed line.
#include <catch2/catch.hpp>

#include <sstream>

#include "canlog/candump_log.hpp"

namespace {
using sftc::hal::CanFrame;
using sftc::sil::Direction;
using sftc::sil::format_candump_line;
using sftc::sil::LoggedFrame;
using sftc::sil::parse_candump_line;

CanFrame classic(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}
LoggedFrame parsed(const std::string& line) {
  LoggedFrame f;
  const std::string what = parse_candump_line(line, f);
  INFO(line);
  REQUIRE(what.empty());
  return f;
}

std::string reason(const std::string& line) {
  LoggedFrame f;
  return parse_candump_line(line, f);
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
  CHECK(parse_candump_line("(1.000000) vcan0 123#001", f) ==
        "data '001' has an odd number of hex digits");
  CHECK(parse_candump_line("(1.000000) vcan0 123#001122334455667788", f) ==
        "payload of 9 bytes is not a valid classic CAN length");
  CHECK(parse_candump_line("(1.0) vcan0 123#00", f) ==
        "timestamp '1.0' needs 6 or 9 fractional digits, has 1");
  // Error frames (CAN_ERR_FLAG in an 8-digit id) are read; tests/sil/replay has every form.
  CHECK(parse_candump_line("(1.000000) vcan0 20000080#0000000000000000", f).empty());
  CHECK(f.frame.error);
  std::istringstream log("# comment\n(1.000000) vcan0 123#00\n(2.000000) vcan0 XYZ#00\n");
  std::vector<LoggedFrame> frames;
  std::string error;
  CHECK_FALSE(sftc::sil::read_candump_log(log, "bus.log", frames, error));
  CHECK(error == "bus.log:3: id 'XYZ' is not hexadecimal");
  CHECK(frames.size() == 1);
}

// Property: the forms of a classic frame: 3- and 8-digit ids, empty payload, '.' separators.
TEST_CASE("candump: classic standard and extended data frames", "[candump]") {
  const auto a = parsed("(1700000000.123456) vcan0 123#0011AABB");
  CHECK(a.time_ns == 1700000000123456000ULL);
  CHECK(a.time_digits == 6);
  CHECK(a.iface == "vcan0");
  CHECK(a.direction == Direction::kNone);
  CHECK(a.frame.id == 0x123);
  CHECK_FALSE(a.frame.extended);
  CHECK_FALSE(a.frame.fd);
  CHECK(a.frame.len == 4);
  CHECK(a.frame.data[3] == 0xBB);
  CHECK(a.frame.timestamp_us == 1700000000123456ULL);

  const auto b = parsed("(0.000001) can1 1ABCDEF0#");
  CHECK(b.frame.extended);
  CHECK(b.frame.id == 0x1ABCDEF0);
  CHECK(b.frame.len == 0);

  const auto c = parsed("(5.000000) vcan0 7FF#11.22.33");
  CHECK(c.frame.len == 3);
  CHECK(c.frame.data[2] == 0x33);
}

// Property: 9 fractional digits keep nanoseconds and are written back with 9.
TEST_CASE("candump: nanosecond timestamps", "[candump]") {
  const auto f = parsed("(0000000012.123456789) vcan0 100#01");
  CHECK(f.time_ns == 12123456789ULL);
  CHECK(f.time_digits == 9);
  CHECK(format_candump_line(f) == "(0000000012.123456789) vcan0 100#01");
}

// Property: the direction python-can and newer can-utils append, also after a remote frame.
TEST_CASE("candump: trailing R / T direction", "[candump]") {
  CHECK(parsed("(1.000000) vcan0 100#01 R").direction == Direction::kRx);
  CHECK(parsed("(1.000000) vcan0 100#01 T").direction == Direction::kTx);
  const auto r = parsed("(100.000250) vcan0 123#R R");
  CHECK(r.frame.rtr);
  CHECK(r.direction == Direction::kRx);
  CHECK(format_candump_line(r) == "(0000000100.000250) vcan0 123#R R");
}

// Property: remote frames with and without a requested length.
TEST_CASE("candump: remote frames", "[candump]") {
  const auto a = parsed("(1.000000) vcan0 123#R");
  CHECK(a.frame.rtr);
  CHECK(a.frame.len == 0);
  const auto b = parsed("(1.000000) vcan0 00000123#R8");
  CHECK(b.frame.rtr);
  CHECK(b.frame.extended);
  CHECK(b.frame.len == 8);
  CHECK(sftc::sil::format_candump_frame(b.frame) == "00000123#R8");
}

// Property: an 8-digit id with CAN_ERR_FLAG is an error frame; written back the same.
TEST_CASE("candump: error frames", "[candump]") {
  const auto e = parsed("(1.000000) vcan0 20000080#0000000000000000");
  CHECK(e.frame.error);
  CHECK(e.frame.id == 0x80);
  CHECK(e.frame.len == 8);
  CHECK(sftc::sil::format_candump_frame(e.frame) == "20000080#0000000000000000");
  const auto p = parsed("(100.000400) vcan0 20000080#");  // as python-can writes one
  CHECK(p.frame.error);
  CHECK(p.frame.len == 0);
}

// Property: the FD flags nibble: BRS, ESI, and FDF (accepted; implied by '##').
TEST_CASE("candump: CAN FD flags", "[candump]") {
  const auto a = parsed("(1.000000) vcan0 100##1000102030405060708090A0B");
  CHECK(a.frame.fd);
  CHECK(a.frame.brs);
  CHECK_FALSE(a.frame.esi);
  CHECK(a.frame.len == 12);
  const auto b = parsed("(1.000000) vcan0 100##2");
  CHECK(b.frame.esi);
  CHECK_FALSE(b.frame.brs);
  CHECK(b.frame.len == 0);
  const auto c = parsed("(1.000000) vcan0 100##5AA");
  CHECK(c.frame.brs);
  CHECK(sftc::sil::format_candump_frame(c.frame) == "100##1AA");
  CHECK(sftc::sil::format_candump_frame(parsed("(1.000000) vcan0 100##3").frame) == "100##3");
}

// Property: the exact reason for each kind of malformed line.
TEST_CASE("candump: malformed lines get their exact reason", "[candump]") {
  CHECK(reason("1.000000 vcan0 123#00") ==
        "expected '(SEC.FRAC) IFACE ID#DATA', got '1.000000 vcan0 123#00'");
  CHECK(reason("(1.000000 vcan0 123#00") == "timestamp has no closing ')'");
  CHECK(reason("(1.0) vcan0 123#00") == "timestamp '1.0' needs 6 or 9 fractional digits, has 1");
  CHECK(reason("(1.0000000) vcan0 123#00") ==
        "timestamp '1.0000000' needs 6 or 9 fractional digits, has 7");
  CHECK(reason("(1) vcan0 123#00") == "timestamp '1' has no '.'");
  CHECK(reason("(x.000000) vcan0 123#00") ==
        "timestamp seconds 'x' are not a number of at most 11 digits");
  CHECK(reason("(1.00000a) vcan0 123#00") == "timestamp fraction '00000a' is not decimal");
  CHECK(reason("(1.000000)vcan0 123#00") == "expected a blank after the timestamp");
  CHECK(reason("(1.000000) vcan0") == "expected 'IFACE ID#DATA' after the timestamp");
  CHECK(reason("(1.000000) vcan0 12300") == "frame '12300' has no '#'");
  CHECK(reason("(1.000000) vcan0 12#00") ==
        "id '12' must be 3 (standard) or 8 (extended) hex digits");
  CHECK(reason("(1.000000) vcan0 XYZ#00") == "id 'XYZ' is not hexadecimal");
  CHECK(reason("(1.000000) vcan0 800#00") == "standard id '800' exceeds 7FF");
  CHECK(reason("(1.000000) vcan0 40000000#00") ==
        "extended id '40000000' sets bits above the 29-bit identifier");
  CHECK(reason("(1.000000) vcan0 E0000080#00") ==
        "error frame id 'E0000080' sets bits above the 29-bit identifier");
  CHECK(reason("(1.000000) vcan0 20000080##100") ==
        "error frames are classic CAN: '##' (CAN FD) is not allowed");
  CHECK(reason("(1.000000) vcan0 20000080#R") == "an error frame cannot be a remote frame");
  CHECK(reason("(1.000000) vcan0 100##") == "CAN FD frame lacks its flags nibble after '##'");
  CHECK(reason("(1.000000) vcan0 100##G00") == "CAN FD flags 'G' is not a hex digit");
  CHECK(reason("(1.000000) vcan0 100##800") ==
        "CAN FD flags '8' set an undefined bit (known: 1 BRS, 2 ESI, 4 FDF)");
  CHECK(reason("(1.000000) vcan0 123#R9") == "remote frame length '9' must be one digit 0..8");
  CHECK(reason("(1.000000) vcan0 123#R12") == "remote frame length '12' must be one digit 0..8");
  CHECK(reason("(1.000000) vcan0 123#001") == "data '001' has an odd number of hex digits");
  CHECK(reason("(1.000000) vcan0 123#0.011") == "data '0.011' has an odd number of hex digits");
  CHECK(reason("(1.000000) vcan0 123#00GG") == "data '00GG' is not hex");
  CHECK(reason("(1.000000) vcan0 123#001122334455667788") ==
        "payload of 9 bytes is not a valid classic CAN length");
  CHECK(reason("(1.000000) vcan0 123##1" + std::string(26, '0')) ==
        "payload of 13 bytes is not a valid CAN FD length");
  CHECK(reason("(1.000000) vcan0 123##1" + std::string(130, '0')) ==
        "data '" + std::string(130, '0') + "' is longer than 64 bytes");
  CHECK(reason("(1.000000) vcan0 123#00 X") ==
        "unexpected 'X' after the frame (only the direction R or T may follow)");
  CHECK(reason("(1.000000) vcan0 123#00 R T") ==
        "unexpected 'R' after the frame (only the direction R or T may follow)");
}

// Property: comments and blank lines are the only lines skipped; the reader names file and line.
TEST_CASE("candump: reader skips only comments and blank lines", "[candump]") {
  std::istringstream log(
      "# comment\n\n   \n  # indented comment\n(1.000000) vcan0 123#00\r\n(2.000000) vcan0 "
      "XYZ#00\n");
  std::vector<LoggedFrame> frames;
  std::string error;
  CHECK_FALSE(sftc::sil::read_candump_log(log, "bus.log", frames, error));
  CHECK(error == "bus.log:6: id 'XYZ' is not hexadecimal");
  CHECK(frames.size() == 1);

  std::istringstream text_line("(1.000000) vcan0 123#00\nnot a frame\n");
  frames.clear();
  CHECK_FALSE(sftc::sil::read_candump_log(text_line, "x.log", frames, error));
  CHECK(error == "x.log:2: expected '(SEC.FRAC) IFACE ID#DATA', got 'not a frame'");
}

// Property: whatever the writer produces reads back to the same frame (all kinds).
TEST_CASE("candump: writer output round-trips through the reader", "[candump]") {
  std::vector<LoggedFrame> frames;
  for (int kind = 0; kind < 6; ++kind) {
    LoggedFrame f;
    f.time_ns = 1234567890123000ULL + static_cast<std::uint64_t>(kind) * 1000U;
    f.iface = kind % 2 == 0 ? "vcan0" : "udp47310";
    f.direction = static_cast<Direction>(kind % 3);
    CanFrame& c = f.frame;
    c.id = 0x100U + static_cast<std::uint32_t>(kind);
    switch (kind) {
      case 0:
        c.len = 8;
        break;
      case 1:
        c.extended = true;
        c.id = 0x1ABCDEF0;
        c.len = 3;
        break;
      case 2:
        c.fd = true;
        c.brs = true;
        c.esi = true;
        c.len = 64;
        break;
      case 3:
        c.rtr = true;
        c.len = 5;
        break;
      case 4:
        c.error = true;
        c.extended = true;
        c.id = 0x4;
        c.len = 8;
        break;
      default:
        c.fd = true;
        c.len = 0;
        f.time_digits = 9;
        f.time_ns += 7;
        break;
    }
    for (std::uint8_t i = 0; i < c.len && !c.rtr; ++i)
      c.data[i] = static_cast<std::uint8_t>(31 * i + kind);
    c.timestamp_us = f.time_ns / 1000U;
    frames.push_back(f);
  }
  std::stringstream text;
  sftc::sil::write_candump_log(text, frames);
  std::vector<LoggedFrame> back;
  std::string error;
  REQUIRE(sftc::sil::read_candump_log(text, "round-trip", back, error));
  REQUIRE(back.size() == frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const CanFrame& a = frames[k].frame;
    const CanFrame& b = back[k].frame;
    INFO(k);
    CHECK(back[k].time_ns == frames[k].time_ns);
    CHECK(back[k].iface == frames[k].iface);
    CHECK(back[k].direction == frames[k].direction);
    CHECK(b.id == a.id);
    CHECK(b.extended == a.extended);
    CHECK(b.fd == a.fd);
    CHECK(b.brs == a.brs);
    CHECK(b.esi == a.esi);
    CHECK(b.rtr == a.rtr);
    CHECK(b.error == a.error);
    CHECK(b.len == a.len);
    CHECK(b.data == a.data);
    CHECK(b.timestamp_us == a.timestamp_us);
  }
}

// Property: candump -d's DROPCOUNT lines are skipped like canplayer does, and counted with the
// frames they say were dropped.
TEST_CASE("candump: DROPCOUNT lines are counted, not refused", "[candump]") {
  const std::string log =
      "(1.000000) vcan0 123#00\n"
      "DROPCOUNT: dropped 3 CAN frames on 'vcan0' socket (total drops 3)\n"
      "DROPCOUNT: dropped 1 CAN frame on 'vcan0' socket (total drops 4)\n"
      "(2.000000) vcan0 123#01\n";
  std::vector<LoggedFrame> frames;
  std::string error;
  sftc::sil::LogStats stats;
  REQUIRE(sftc::sil::read_candump_text(log, "d.log", frames, error, &stats));
  CHECK(frames.size() == 2);
  CHECK(stats.dropcount_lines == 2);
  CHECK(stats.dropped_frames == 4);
}

// Property: a raw DLC 9..F after 8 data bytes (len8_dlc) is read and written back unchanged.
TEST_CASE("candump: raw DLC forms round-trip", "[candump]") {
  const auto f = parsed("(1.000000) vcan0 123#1122334455667788_9");
  CHECK(f.frame.len == 8);
  CHECK(f.raw_dlc == 9);
  CHECK(sftc::sil::format_candump_line(f) == "(0000000001.000000) vcan0 123#1122334455667788_9");
  const auto r = parsed("(1.000000) vcan0 123#R8_F");
  CHECK(r.frame.rtr);
  CHECK(r.frame.len == 8);
  CHECK(r.raw_dlc == 15);
  CHECK(sftc::sil::format_candump_line(r) == "(0000000001.000000) vcan0 123#R8_F");
  CHECK(reason("(1.000000) vcan0 123#11223344_9") ==
        "raw DLC '_9' needs 8 data bytes, the frame has 4");
  CHECK(reason("(1.000000) vcan0 123#1122334455667788_8") ==
        "raw DLC '_8' must be one hex digit 9..F");
}

// Property: a CAN XL frame (ID###...) is refused with a message that names CAN XL.
TEST_CASE("candump: CAN XL frames get a clear message", "[candump]") {
  CHECK(reason("(1.000000) vcan0 123###80000000000000#11") ==
        "CAN XL frame '123###80000000000000#11' is not supported (classic CAN and CAN FD only)");
}

// Property: the writer never drops time: a frame whose time has a sub-microsecond part (an ASC
// log's summed relative times) is written with nine digits even when its source had six
// (fuzz_asc_line).
TEST_CASE("candump: writer keeps nanoseconds that six digits would lose", "[candump]") {
  LoggedFrame f;
  f.time_ns = 38002201020ULL;
  f.time_digits = 6;
  f.iface = "2";
  f.frame.id = 0x100;
  const std::string line = format_candump_line(f);
  CHECK(line.rfind("(0000000038.002201020) 2 100#", 0) == 0);
  LoggedFrame back;
  REQUIRE(parse_candump_line(line, back).empty());
  CHECK(back.time_ns == f.time_ns);
}
