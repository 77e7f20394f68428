// The ASC reader (canlog/asc_log.hpp) on the lines python-can's ASCWriter writes, and the exact
// reason for every malformed line. tests/sil/replay/python_can_interop.py reads real ASCWriter
// files.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "canlog/asc_log.hpp"
#include "canlog/can_log.hpp"
#include "canlog/frame_sink.hpp"
#include "canlog/frame_source.hpp"

namespace {
using sftc::sil::AscState;
using sftc::sil::Direction;
using sftc::sil::LoggedFrame;

// A file as python-can 4.1's ASCWriter writes it (CANFD lines padded exactly as its format does).
const char* const kPythonCanAsc =
    "date Mon Dec 14 08:56:42.595 PM 2026\n"
    "base hex  timestamps absolute\n"
    "internal events logged\n"
    "Begin Triggerblock Thu Jan 01 12:01:40.0 AM 1970\n"
    " 0.000000 Start of measurement\n"
    " 0.000000 1  100x            Rx   d 8 00 01 02 03 04 05 06 07\n"
    " 0.000250 1  123             Rx   r 4 \n"
    " 0.000400 1  ErrorFrame\n"
    " 0.001000 CANFD   1 Rx        100                                   1 0 9 12 00 01 02 03 04 "
    "05 06 07 08 09 "
    "0A 0B        0    0     3000        0        0        0        0        0\n"
    " 0.002000 CANFD   1 Tx        100                                   0 1 0  0         0    0   "
    "  5000        0 "
    "       0        0        0        0\n"
    " 0.003000 4  7               Tx   d 0 \n"
    "End TriggerBlock\n";

std::string reason(const std::string& line, int base = 16) {
  AscState state;
  state.base = base;
  LoggedFrame f;
  bool is_frame = false;
  return sftc::sil::parse_asc_line(line, state, f, is_frame);
}
}  // namespace

// Property: every line python-can writes is read: frames with their kinds, header and events
// without.
TEST_CASE("ASC: a file as python-can writes it", "[replay][asc]") {
  std::istringstream in(kPythonCanAsc);
  std::vector<LoggedFrame> f;
  std::string error;
  REQUIRE(sftc::sil::read_asc_log(in, "t.asc", f, error));
  REQUIRE(f.size() == 6);
  CHECK(f[0].time_ns == 0);
  CHECK(f[0].iface == "1");
  CHECK(f[0].direction == Direction::kRx);
  CHECK(f[0].frame.extended);
  CHECK(f[0].frame.id == 0x100);
  CHECK(f[0].frame.len == 8);
  CHECK(f[0].frame.data[7] == 7);
  CHECK(f[1].time_ns == 250000);
  CHECK(f[1].frame.rtr);
  CHECK(f[1].frame.len == 4);
  CHECK(f[2].frame.error);
  CHECK(f[3].frame.fd);
  CHECK(f[3].frame.brs);
  CHECK(f[3].frame.len == 12);
  CHECK(f[3].frame.data[11] == 0x0B);
  CHECK(f[4].frame.fd);
  CHECK(f[4].frame.esi);
  CHECK(f[4].direction == Direction::kTx);
  CHECK(f[4].frame.len == 0);
  CHECK(f[5].iface == "4");
  CHECK(f[5].frame.id == 7);
  CHECK(f[5].frame.len == 0);
  CHECK(f[5].time_us() == 3000);
}

// Property: read_can_log tells ASC from candump by the content.
TEST_CASE("ASC: format detection", "[replay][asc]") {
  std::vector<LoggedFrame> f;
  std::string error;
  sftc::sil::LogFormat format{};
  REQUIRE(sftc::sil::read_can_text(kPythonCanAsc, "t.asc", f, error, &format));
  CHECK(format == sftc::sil::LogFormat::kAsc);
  CHECK(sftc::sil::detect_log_format("\n(1.000000) vcan0 100#00\n") ==
        sftc::sil::LogFormat::kCandump);
  CHECK(sftc::sil::detect_log_format("# comment\n") == sftc::sil::LogFormat::kCandump);
  CHECK(sftc::sil::detect_log_format("// comment\n") == sftc::sil::LogFormat::kAsc);
  CHECK(sftc::sil::detect_log_format("   0.000100 1  100 Rx d 0\n") == sftc::sil::LogFormat::kAsc);
}

// Property: "base dec" makes ids, DLCs and bytes decimal.
TEST_CASE("ASC: decimal base", "[replay][asc]") {
  std::istringstream in("base dec timestamps relative\n 1.5 2  256 Tx d 2 10 255\n");
  std::vector<LoggedFrame> f;
  std::string error;
  REQUIRE(sftc::sil::read_asc_log(in, "d.asc", f, error));
  REQUIRE(f.size() == 1);
  CHECK(f[0].time_ns == 1500000000ULL);
  CHECK(f[0].frame.id == 256);
  CHECK(f[0].frame.data[0] == 10);
  CHECK(f[0].frame.data[1] == 255);
}

// Property: the exact reason for each kind of malformed line.
TEST_CASE("ASC: malformed lines get their exact reason", "[replay][asc]") {
  CHECK(reason("base oct") == "base must be hex or dec, got 'oct'");
  CHECK(reason("base hex timestamps sometimes") ==
        "expected 'base hex|dec [timestamps absolute|relative]'");
  CHECK(reason("hello world") ==
        "expected a header line, a comment or 'TIMESTAMP ...': timestamp 'hello' has no '.'");
  CHECK(reason(" 1.0000000000 1 100 Rx d 0") ==
        "expected a header line, a comment or 'TIMESTAMP ...': timestamp '1.0000000000' needs 1 to "
        "9 fractional "
        "digits, has 10");
  CHECK(reason(" 1.000000") == "nothing after the timestamp");
  CHECK(reason(" 1.000000 1  100") ==
        "expected 'CHANNEL ID Rx|Tx d|r DLC [BYTES]' after the timestamp");
  CHECK(reason(" 1.000000 1  10G Rx d 0") == "id '10G' is not a hex number (with 'x' if extended)");
  CHECK(reason(" 1.000000 1  800 Rx d 0") == "standard id '800' is out of range");
  CHECK(reason(" 1.000000 1  20000000x Rx d 0") == "extended id '20000000x' is out of range");
  CHECK(reason(" 1.000000 1  100 Rcv d 0") == "direction must be Rx or Tx, got 'Rcv'");
  CHECK(reason(" 1.000000 1  100 Rx q 0") == "frame type must be d (data) or r (remote), got 'q'");
  CHECK(reason(" 1.000000 1  100 Rx d") == "data frame lacks its DLC");
  CHECK(reason(" 1.000000 1  100 Rx d G") == "DLC 'G' is not 0..15");
  CHECK(reason(" 1.000000 1  100 Rx d 9 00 00 00 00 00 00 00 00") ==
        "classic DLC '9' above 8 is not supported");
  CHECK(reason(" 1.000000 1  100 Rx d 3 00 01") == "expected 3 data bytes, found 2");
  CHECK(reason(" 1.000000 1  100 Rx d 2 00 1FF") == "data byte '1FF' is not a hex byte");
  CHECK(reason(" 1.000000 1  100 Rx d 1 00 Lenght = 0") ==
        "unexpected 'Lenght' after 1 data bytes");
  CHECK(reason(" 1.000000 1  100 Rx d 1 00 Length 0") == "unexpected 'Length' after 1 data bytes");
  CHECK(reason(" 1.000000 1  100 Rx d 1 00 Length =") == "trailer Length = lacks its value");
  CHECK(reason(" 1.000000 1  100 Rx d 1 00 BitCount = 4F") ==
        "trailer BitCount = '4F' is not a decimal number");
  CHECK(reason(" 1.000000 1  100 Rx d 1 00 Length = 0 BitCount = 0 ID = 100") ==
        "trailer ID = 100 is not the frame's id (256)");
  CHECK(reason(" 1.000000 1  100x Rx d 1 00 ID = 256") ==
        "trailer ID = 256 is not the frame's id (256x)");
  CHECK(reason(" 1.000000 1  100 Rx r 2 00") == "unexpected '00' after the remote frame's DLC");
  CHECK(reason(" 1.000000 CANFD x Rx 100 1 0 0 0") == "CANFD channel 'x' is not a number");
  CHECK(reason(" 1.000000 CANFD 1 Rx") ==
        "expected 'CANFD CHANNEL Rx|Tx ID ...' after the timestamp");
  CHECK(reason(" 1.000000 CANFD 1 Rx 100 1 0") ==
        "expected 'BRS ESI DLC LENGTH' after the CANFD id");
  CHECK(reason(" 1.000000 CANFD 1 Rx 100 2 0 0 0") == "BRS must be 0 or 1, got '2'");
  CHECK(reason(" 1.000000 CANFD 1 Rx 100 1 x 0 0") == "ESI must be 0 or 1, got 'x'");
  CHECK(reason(" 1.000000 CANFD 1 Rx 100 1 0 9 11") ==
        "DLC 9 means 12 bytes, the data length says 11");
  CHECK(reason(" 1.000000 CANFD 1 Rx 100 1 0 1 1 00 0 0 3000 0 0 0 0 0 0") ==
        "9 words after the 1 data bytes, at most 8 expected (duration, length, flags, CRC, bit "
        "timings)");
  CHECK(reason(" 1.000000 CANFD 1 Rx 100 1 0 1 1 00 0 zz") == "trailer word 'zz' is not a number");
  CHECK(reason(" 1.000000 1  256 Rx d 1 256", 10) == "data byte '256' is not a decimal byte");
}

// Property: a symbolic name between id and BRS is allowed (python-can's rule: not all digits).
TEST_CASE("ASC: CANFD line with a symbolic name", "[replay][asc]") {
  AscState state;
  LoggedFrame f;
  bool is_frame = false;
  REQUIRE(sftc::sil::parse_asc_line(" 2.5 CANFD 2 Tx 1ABx SENSORS 1 1 1 1 AA", state, f, is_frame)
              .empty());
  CHECK(is_frame);
  CHECK(f.iface == "2");
  CHECK(f.frame.extended);
  CHECK(f.frame.id == 0x1AB);
  CHECK(f.frame.esi);
  CHECK(f.frame.data[0] == 0xAA);
}

// Property: the reader names file and line of the first bad line and keeps the frames before it.
TEST_CASE("ASC: reader names file and line", "[replay][asc]") {
  std::istringstream in("date x\n// comment\n 0.1 1 100 Rx d 0\n 0.2 1 100 Rx d 0 extra\n");
  std::vector<LoggedFrame> f;
  std::string error;
  CHECK_FALSE(sftc::sil::read_asc_log(in, "bad.asc", f, error));
  CHECK(error == "bad.asc:4: unexpected 'extra' after 0 data bytes");
  CHECK(f.size() == 1);
}

namespace {
std::vector<LoggedFrame> read_asc(const std::string& text) {
  std::vector<LoggedFrame> f;
  std::string error;
  INFO(error);
  REQUIRE(sftc::sil::read_asc_text(text, "t.asc", f, error));
  return f;
}
}  // namespace

// Property: under "timestamps relative" each timestamp is the gap since the previous line's.
TEST_CASE("ASC: relative timestamps accumulate", "[replay][asc]") {
  const auto f = read_asc(
      "base hex  timestamps relative\n 0.100000 1 100 Rx d 0\n 0.250000 1 100 Rx d 0\n"
      " 0.000500 CANFD 1 Rx 100 1 0 1 1 AA\n");
  REQUIRE(f.size() == 3);
  CHECK(f[0].time_ns == 100000000U);
  CHECK(f[1].time_ns == 350000000U);
  CHECK(f[2].time_ns == 350500000U);
}

// Property: a CANFD line whose flags word lacks the FD bit (0x1000) is a classic frame.
TEST_CASE("ASC: CANFD line without the FD flag is a classic frame", "[replay][asc]") {
  const auto f = read_asc(
      " 1.000000 CANFD 1 Rx 123 0 0 8 8 00 11 22 33 44 55 66 77 0 0 0 0 0 0 0 0\n"
      " 1.000100 CANFD 1 Rx 124 0 0 4 0 0 0 10 0 0 0 0 0\n");
  REQUIRE(f.size() == 2);
  CHECK_FALSE(f[0].frame.fd);
  CHECK(f[0].frame.len == 8);
  CHECK(f[0].frame.data[7] == 0x77);
  CHECK(f[1].frame.rtr);
  CHECK_FALSE(f[1].frame.fd);
  CHECK(f[1].frame.len == 4);
}

// Property: BRS and ESI come from the flags word (0x2000, 0x4000) when the line has one.
TEST_CASE("ASC: CANFD BRS and ESI are read from the flags word", "[replay][asc]") {
  const auto f = read_asc(
      " 1.000000 CANFD 1 Rx 100 0 0 1 1 AA 0 0 3000 0 0 0 0 0\n"
      " 1.000000 CANFD 1 Rx 100 1 0 1 1 AA 0 0 5000 0 0 0 0 0\n");
  REQUIRE(f.size() == 2);
  CHECK(f[0].frame.fd);
  CHECK(f[0].frame.brs);
  CHECK_FALSE(f[0].frame.esi);
  CHECK(f[1].frame.fd);
  CHECK_FALSE(f[1].frame.brs);
  CHECK(f[1].frame.esi);
}

namespace {
// A log as CANoe writes it (Vector's ASC format: "Length = <duration ns> BitCount = <bits> ID =
// <decimal id>[x]" after a classic frame's bytes, error frames with their ECC, channel status and
// statistic events, transmit requests, the CANFD line's eight trailing words).
const char* const kCanoeAsc =
    "date Wed Jun 15 02:17:52.129 pm 2022\n"
    "base hex  timestamps absolute\n"
    "internal events logged\n"
    "// version 13.0.0\n"
    "// Measurement UUID: 7c5b0e1e-6a3e-4b0c-9f5e-2b2d2c4a7d11\n"
    "Begin Triggerblock Wed Jun 15 02:17:52.129 pm 2022\n"
    "   0.000000 Start of measurement\n"
    "   0.000000 CAN 1 Status:chip status error active\n"
    "   0.000000 CAN 2 Status:chip status error active\n"
    "   0.015991 1  6F9             Rx   d 8 05 0C 00 00 00 00 00 00  Length = 241015 BitCount = "
    "124 ID = 1785\n"
    "   0.016335 2  18EBFF00x       Rx   d 8 01 02 03 04 05 06 07 08  Length = 281910 BitCount = "
    "145 ID = 418119424x\n"
    "   0.017000 1  123             Tx   r 8  Length = 0 BitCount = 0 ID = 291\n"
    "   0.018000 1  ErrorFrame ECC: 10100010\n"
    "   0.019000 1  100             TxRq d 2 AA BB\n"
    "   0.020000 CANFD   1 Rx        1a1  Engine_FD                        1 0 a 16 00 01 02 03 04 "
    "05 06 07 08 09 0A 0B 0C 0D 0E 0F   130000  130 303000 3e0c 46500250 4b140250 20011736 "
    "2001040d\n"
    "   1.000000 1  Statistic: D 2 R 1 XD 0 XR 0 E 1 O 0 B 0.05%\n"
    "   1.500000 Log trigger event\n"
    "End TriggerBlock\n";

std::vector<LoggedFrame> read_stream(const std::string& text, std::string& error,
                                     sftc::sil::LogStats& stats) {
  std::vector<LoggedFrame> out;
  auto source = sftc::sil::memory_frame_source(text, "canoe.asc", error);
  REQUIRE(source);
  LoggedFrame f;
  while (source->next(f)) out.push_back(f);
  error = source->error();
  stats = source->stats();
  return out;
}
}  // namespace

// Property: a log CANoe wrote reads whole: trailers checked and dropped, events skipped and
// counted, each frame with its own channel.
TEST_CASE("ASC: a log as CANoe writes it", "[replay][asc]") {
  std::string error;
  sftc::sil::LogStats stats;
  const auto frames = read_stream(kCanoeAsc, error, stats);
  REQUIRE(error.empty());
  REQUIRE(frames.size() == 5);
  CHECK(frames[0].frame.id == 0x6F9);
  CHECK(frames[0].frame.len == 8);
  CHECK(frames[0].frame.data[1] == 0x0C);
  CHECK(frames[0].iface == "1");
  CHECK(frames[0].time_ns == 15991000);
  CHECK(frames[1].frame.id == 0x18EBFF00);
  CHECK(frames[1].frame.extended);
  CHECK(frames[1].iface == "2");
  CHECK(frames[1].frame.data[7] == 0x08);
  CHECK(frames[2].frame.rtr);
  CHECK(frames[2].frame.len == 8);
  CHECK(frames[2].direction == Direction::kTx);
  CHECK(frames[3].frame.error);
  CHECK(frames[4].frame.fd);
  CHECK(frames[4].frame.brs);
  CHECK_FALSE(frames[4].frame.esi);
  CHECK(frames[4].frame.len == 16);
  CHECK(frames[4].frame.data[15] == 0x0F);
  // two Status lines, the TxRq, the Statistic line, the trigger event
  CHECK(stats.skipped_events == 5);
}

// Property: the header's date is kept as written, and the ASC writer puts it back.
TEST_CASE("ASC: the start date survives a conversion", "[replay][asc]") {
  std::string error;
  sftc::sil::LogStats stats;
  const auto frames = read_stream(kCanoeAsc, error, stats);
  REQUIRE(error.empty());
  CHECK(stats.start_date == "Wed Jun 15 02:17:52.129 pm 2022");
  char path[] = "/tmp/sftc_asc_date_XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  close(fd);
  auto sink = sftc::sil::open_frame_sink(path, sftc::sil::LogFormat::kAsc, error);
  REQUIRE(sink);
  sink->set_start_date(stats.start_date);
  for (const auto& f : frames) REQUIRE(sink->write(f));
  REQUIRE(sink->finish());
  std::ifstream in(path);
  std::ostringstream all;
  all << in.rdbuf();
  const std::string text = all.str();
  std::remove(path);
  CHECK(text.rfind("date Wed Jun 15 02:17:52.129 pm 2022\n", 0) == 0);
  CHECK(text.find("Begin Triggerblock Wed Jun 15 02:17:52.129 pm 2022\n") != std::string::npos);
  sftc::sil::LogStats again;
  const auto back = read_stream(text, error, again);
  REQUIRE(error.empty());
  CHECK(again.start_date == stats.start_date);
  REQUIRE(back.size() == frames.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    CHECK(back[i].frame.id == frames[i].frame.id);
    CHECK(back[i].iface == frames[i].iface);
    CHECK(back[i].time_ns == frames[i].time_ns);
  }
}

// Property: an event line is counted, never a frame nor an error, whatever bus or event it names.
TEST_CASE("ASC: event lines are skipped and counted", "[replay][asc]") {
  for (const char* line :
       {" 1.000000 CAN 1 Status:chip status error passive", " 1.000000 1  Statistic: D 0 R 0",
        " 1.000000 1  SV: 1 0 1 ::Var 2", " 1.000000 1  100 TxRq d 1 00",
        " 1.000000 CANFD 1 TxRq 100 1 0 1 1 00", " 1.000000 Log trigger event",
        " 1.000000 L1 Rx 1A 2 00 11 checksum = 0"}) {
    AscState state;
    LoggedFrame f;
    bool is_frame = true;
    CHECK(sftc::sil::parse_asc_line(line, state, f, is_frame).empty());
    CHECK_FALSE(is_frame);
    CHECK(state.skipped_events == 1);
  }
}
