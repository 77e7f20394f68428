// The streaming readers (canlog/frame_source.hpp) on BLF (canlog/blf_log.hpp) and gzip input: every
// frame kind through our BLF writer and back, the object types Vector tools write that python-can
// does not, unknown objects, the resolution flags, and errors at a byte offset.
#include <zlib.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "canlog/blf_log.hpp"
#include "canlog/frame_source.hpp"

namespace {
using sftc::sil::Direction;
using sftc::sil::LoggedFrame;

std::vector<LoggedFrame> read_all(const std::string& bytes, std::string& error,
                                  sftc::sil::LogStats* stats = nullptr) {
  std::vector<LoggedFrame> out;
  auto source = sftc::sil::memory_frame_source(bytes, "t.blf", error);
  if (!source) return out;  // error says why
  LoggedFrame f;
  while (source->next(f)) out.push_back(f);
  error = source->error();
  if (stats != nullptr) *stats = source->stats();
  return out;
}

std::string blf_of(const std::vector<LoggedFrame>& frames) {
  std::FILE* tmp = std::tmpfile();
  REQUIRE(tmp != nullptr);
  sftc::sil::BlfWriter w(tmp);
  for (const auto& f : frames) REQUIRE(w.write(f));
  REQUIRE(w.finish());
  std::string bytes(static_cast<std::size_t>(std::ftell(tmp)), '\0');
  std::rewind(tmp);
  REQUIRE(std::fread(&bytes[0], 1, bytes.size(), tmp) == bytes.size());
  std::fclose(tmp);
  return bytes;
}

LoggedFrame frame(std::uint64_t t_ns, std::uint32_t id, std::uint8_t len) {
  LoggedFrame f;
  f.time_ns = t_ns;
  f.time_digits = 9;
  f.iface = "1";
  f.direction = Direction::kRx;
  f.frame.id = id;
  f.frame.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.frame.data[i] = static_cast<std::uint8_t>(i * 7 + 1);
  f.frame.timestamp_us = t_ns / 1000;
  return f;
}

void put32(std::string& s, std::size_t at, std::uint32_t v) {
  std::memcpy(&s[at], &v, 4);
}
void put16(std::string& s, std::size_t at, std::uint16_t v) {
  std::memcpy(&s[at], &v, 2);
}

/// An object with a v1 header: type, timestamp flags, timestamp, body.
std::string object(std::uint32_t type, std::uint32_t flags, std::uint64_t stamp,
                   const std::string& body) {
  std::string o(32, '\0');
  std::memcpy(&o[0], "LOBJ", 4);
  put16(o, 4, 32);
  put16(o, 6, 1);
  put32(o, 8, static_cast<std::uint32_t>(32 + body.size()));
  put32(o, 12, type);
  put32(o, 16, flags);
  std::memcpy(&o[24], &stamp, 8);
  o += body;
  o.append(o.size() % 4, '\0');
  return o;
}

/// A BLF file of one stored (uncompressed) container with these objects, start time zero.
std::string stored_blf(const std::string& objects) {
  std::string h(144, '\0');
  std::memcpy(&h[0], "LOGG", 4);
  put32(h, 4, 144);
  std::string c(32, '\0');
  std::memcpy(&c[0], "LOBJ", 4);
  put16(c, 4, 16);
  put16(c, 6, 1);
  put32(c, 8, static_cast<std::uint32_t>(32 + objects.size()));
  put32(c, 12, 10);
  put32(c, 24, static_cast<std::uint32_t>(objects.size()));
  c += objects;
  c.append(c.size() % 4, '\0');
  return h + c;
}
}  // namespace

// Property: every frame kind written by BlfWriter reads back as the same frame (all fields).
TEST_CASE("BLF: writer output reads back frame-exact, every kind", "[replay][blf]") {
  const std::uint64_t t0 = 1700000000123456789ULL;
  std::vector<LoggedFrame> in;
  in.push_back(frame(t0, 0x123, 4));
  in.push_back(frame(t0 + 250000, 0x1ABCDEF0, 8));
  in.back().frame.extended = true;
  in.back().direction = Direction::kTx;
  in.back().iface = "2";
  in.push_back(frame(t0 + 300000, 0x321, 4));
  in.back().frame.rtr = true;
  in.push_back(frame(t0 + 400000, 0x100, 24));
  in.back().frame.fd = in.back().frame.brs = true;
  in.push_back(frame(t0 + 500000, 0x100, 64));
  in.back().frame.fd = in.back().frame.esi = true;
  in.back().frame.extended = true;
  in.push_back(frame(t0 + 600000, 0x7FF, 8));
  in.back().raw_dlc = 0xC;
  in.push_back(frame(t0 + 700000, 0x80, 8));
  in.back().frame.error = in.back().frame.extended = true;
  in.back().direction = Direction::kNone;  // CAN_ERROR_EXT as python-can writes it has no direction
  std::string error;
  const auto out = read_all(blf_of(in), error);
  INFO(error);
  CHECK(error.empty());
  REQUIRE(out.size() == in.size());
  for (std::size_t k = 0; k < in.size(); ++k) {
    INFO("frame " << k);
    const auto& a = in[k].frame;
    const auto& b = out[k].frame;
    CHECK(out[k].time_ns == in[k].time_ns);
    CHECK(out[k].iface == in[k].iface);
    CHECK(out[k].direction == in[k].direction);
    CHECK(out[k].raw_dlc == in[k].raw_dlc);
    CHECK((a.id == b.id && a.extended == b.extended && a.fd == b.fd && a.brs == b.brs &&
           a.esi == b.esi && a.rtr == b.rtr && a.error == b.error && a.len == b.len));
    if (!a.rtr) CHECK(std::memcmp(a.data.data(), b.data.data(), a.len) == 0);
  }
}

// Property: an object that continues in the next container is read whole (python-can splits
// containers at 128 KiB wherever that falls); 50 000 frames span several containers.
TEST_CASE("BLF: objects spanning containers", "[replay][blf]") {
  std::vector<LoggedFrame> in;
  for (std::uint32_t k = 0; k < 50000; ++k) {
    in.push_back(frame(1000000ULL * k, k % 0x800, static_cast<std::uint8_t>(k % 9)));
    if (k % 3 == 0) {
      in.back().frame.fd = true;
      in.back().frame.len = 12;
    }
  }
  std::string error;
  const auto out = read_all(blf_of(in), error);
  CHECK(error.empty());
  REQUIRE(out.size() == in.size());
  CHECK(out.back().frame.id == in.back().frame.id);
  CHECK(out[49998].frame.len == in[49998].frame.len);
}

// Property: CAN_FD_MESSAGE_64 and CAN_MESSAGE2 (Vector tools) are read, 10 us timestamps are
// scaled, and an object type the reader does not know is skipped and counted.
TEST_CASE("BLF: FD_MESSAGE_64, MESSAGE2, 10 us stamps, unknown objects", "[replay][blf]") {
  std::string fd64(40 + 12, '\0');
  fd64[0] = 3;                           // channel
  fd64[1] = 9;                           // DLC 9 = 12 bytes
  fd64[2] = 12;                          // valid bytes
  put32(fd64, 4, 0x80000000U | 0x1234);  // extended id
  put32(fd64, 12, 0x1000U | 0x2000U);    // EDL, BRS
  fd64[34] = 1;                          // Tx
  fd64[40] = 0x55;
  std::string msg2(16 + 8, '\0');
  msg2[0] = 1;
  msg2[3] = 2;
  put32(msg2, 4, 0x42);
  msg2[8] = static_cast<char>(0xAA);
  const std::string objects = object(101, 2, 5000, fd64) +
                              object(96, 2, 6000, std::string(40, '\0')) + object(86, 1, 700, msg2);
  std::string error;
  sftc::sil::LogStats stats;
  const auto out = read_all(stored_blf(objects), error, &stats);
  CHECK(error.empty());
  REQUIRE(out.size() == 2);
  CHECK(out[0].iface == "3");
  CHECK(out[0].time_ns == 5000);
  CHECK(out[0].frame.fd);
  CHECK(out[0].frame.brs);
  CHECK(out[0].frame.extended);
  CHECK(out[0].frame.id == 0x1234);
  CHECK(out[0].frame.len == 12);
  CHECK(out[0].frame.data[0] == 0x55);
  CHECK(out[0].direction == Direction::kTx);
  CHECK(out[1].time_ns == 7000000);  // 700 x 10 us
  CHECK(out[1].frame.len == 2);
  CHECK(out[1].frame.data[0] == 0xAA);
  CHECK(stats.unknown_objects == 1);
}

// Property: a file cut inside an object is an error naming the byte offset of that object.
TEST_CASE("BLF: truncated file is an error at the object's byte offset", "[replay][blf]") {
  const std::string whole = stored_blf(object(1, 2, 0, std::string(16, '\0')));
  std::string error;
  read_all(whole.substr(0, whole.size() - 10), error);
  CHECK(error == "t.blf: byte 144: object of type 10 and 80 bytes ends after 70 (truncated file)");
  read_all(whole.substr(0, 100), error);
  CHECK(error == "t.blf: byte 72: file header ends early (truncated file)");
}

// Property: a gzip-compressed log (any format) reads as the plain one; a cut gzip is an error.
TEST_CASE("gzip input reads as the plain log", "[replay][gzip]") {
  const std::string text = "(1.000000) vcan0 123#00\n(2.000000) vcan0 456##1AABB\n";
  std::string gz(256, '\0');
  z_stream z{};
  REQUIRE(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) == Z_OK);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(&gz[0]);
  z.avail_out = static_cast<uInt>(gz.size());
  REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
  gz.resize(z.total_out);
  deflateEnd(&z);
  std::string error;
  const auto out = read_all(gz, error);
  CHECK(error.empty());
  REQUIRE(out.size() == 2);
  CHECK(out[1].frame.fd);
  CHECK(out[1].frame.id == 0x456);
  read_all(gz.substr(0, gz.size() - 12), error);
  CHECK(error == "t.blf: gzip: the compressed data ends early (truncated file)");
}

// Property: a corrupt container is an error at its byte offset: a bad zlib header, and a stream
// shorter or longer than the container's declared uncompressed size.
TEST_CASE("BLF: corrupt container is an error at its byte offset", "[replay][blf]") {
  std::vector<LoggedFrame> frames;
  frames.reserve(50);
  for (int i = 0; i < 50; ++i) frames.push_back(frame(1000000 + i * 1000, 0x100 + i, 8));
  const std::string good = blf_of(frames);
  constexpr std::size_t kContainer = 144, kPlain = kContainer + 16 + 8,
                        kZlib = kContainer + 16 + 16;
  REQUIRE(good.compare(kContainer, 4, "LOBJ") == 0);
  std::string error;
  REQUIRE(read_all(good, error).size() == frames.size());
  REQUIRE(error.empty());

  std::string bad_header = good;
  bad_header[kZlib + 1] = static_cast<char>(bad_header[kZlib + 1] ^ 0x01);
  read_all(bad_header, error);
  CHECK(error.find("t.blf: byte 144: log container does not inflate") == 0);
  CHECK(error.find("corrupt zlib stream") != std::string::npos);

  std::uint32_t plain = 0;
  std::memcpy(&plain, &good[kPlain], 4);
  std::string longer = good;
  put32(longer, kPlain, plain + 1);  // the stream ends before the declared size
  read_all(longer, error);
  CHECK(error.find("t.blf: byte 144: log container does not inflate to its " +
                   std::to_string(plain + 1)) == 0);
  std::string shorter = good;
  put32(shorter, kPlain, plain - 1);  // more data than declared
  read_all(shorter, error);
  CHECK(error.find("t.blf: byte 144: log container does not inflate to its " +
                   std::to_string(plain - 1)) == 0);
}

// Property: a last container that ends inside an object yields no frame, only the error (a fuzz
// find: the error path returned -1 from a bool function, i.e. "a frame", an empty one).
TEST_CASE("BLF: object cut by the end of the last container is an error and no frame",
          "[replay][blf]") {
  std::string body(16, '\0');
  put32(body, 4, 0x123);
  body[3] = 8;
  const std::string whole = object(1, 2, 1000, body + std::string(8, '\x55'));
  std::string error;
  const auto frames = read_all(stored_blf(whole.substr(0, 40)), error);
  CHECK(frames.empty());
  CHECK(error == "t.blf: byte 144: the last container ends inside an object (truncated file)");
}

// Property: a timestamp beyond what a 64-bit ns time (and a text log) can hold is an error, not a
// wrapped-around time (a fuzz find: 2^64 - 1537 ns read as a time no candump line can say).
TEST_CASE("BLF: a timestamp beyond 64-bit ns is an error", "[replay][blf]") {
  std::string body(16, '\0');
  put32(body, 4, 0x123);
  std::string error;
  read_all(stored_blf(object(1, 2, 18446744073709550079ULL, body)), error);
  CHECK(error ==
        "t.blf: object at byte 0 of the containers' data (container at file byte 144): timestamp "
        "18446744073709550079 is beyond year 2554 (not a time)");
  read_all(stored_blf(object(1, 1, 1844674407370955ULL, body)), error);  // 10 us units
  CHECK(error.find("timestamp 1844674407370955 is beyond year 2554") != std::string::npos);
  CHECK(read_all(stored_blf(object(1, 1, 184467440729ULL, body)), error).size() == 1);
  CHECK(error.empty());
}
