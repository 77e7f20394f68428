// The run-time DBC reader (canlog/dbc.hpp) against tests/firmware/protocol/dbc_reader.py (JSON made
// at build time from the same files), its decoding against the firmware codec, and its errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "app/frame_builder.hpp"
#include "canlog/dbc.hpp"
#include "protocol/messages.hpp"

namespace {
using sftc::sil::Dbc;

nlohmann::json load_json(const char* path) {
  std::ifstream f(path);
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

Dbc load_dbc(const std::string& path) {
  Dbc dbc;
  const std::string what = sftc::sil::read_dbc_file(path, dbc);
  INFO(what);
  REQUIRE(what.empty());
  return dbc;
}

bool close(double a, double b) {
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b));
}

void check_same_as_python(const Dbc& dbc, const nlohmann::json& py) {
  REQUIRE(py.at("messages").size() == dbc.messages.size());
  for (const auto& pm : py.at("messages")) {
    const auto* m = dbc.find(pm.at("id").get<std::uint32_t>(), pm.at("extended").get<bool>());
    INFO("message " << pm.at("name"));
    REQUIRE(m != nullptr);
    CHECK(m->name == pm.at("name"));
    CHECK(m->length == pm.at("length").get<unsigned>());
    CHECK(m->sender == pm.at("sender"));
    CHECK(m->fd == pm.at("fd").get<bool>());
    REQUIRE(m->signals.size() == pm.at("signals").size());
    for (std::size_t i = 0; i < m->signals.size(); ++i) {
      const auto& s = m->signals[i];
      const auto& ps = pm.at("signals")[i];
      INFO("signal " << s.name);
      CHECK(s.name == ps.at("name"));
      CHECK(s.start_bit == ps.at("start_bit").get<unsigned>());
      CHECK(s.length == ps.at("length").get<unsigned>());
      CHECK(s.little_endian == (ps.at("byte_order") == "little_endian"));
      CHECK(s.is_signed == ps.at("signed").get<bool>());
      CHECK(close(s.scale, ps.at("scale").get<double>()));
      CHECK(close(s.offset, ps.at("offset").get<double>()));
      CHECK(close(s.min, ps.at("min").get<double>()));
      CHECK(close(s.max, ps.at("max").get<double>()));
      CHECK(s.unit == ps.at("unit"));
      CHECK(s.receivers == ps.at("receivers").get<std::vector<std::string>>());
      std::map<std::string, std::string> choices;
      for (const auto& [k, v] : s.choices) choices[std::to_string(k)] = v;
      CHECK(choices == ps.at("values").get<std::map<std::string, std::string>>());
    }
  }
}

std::string parse_error(const std::string& text) {
  std::istringstream in(text);
  Dbc dbc;
  return sftc::sil::parse_dbc(in, "t.dbc", dbc);
}
}  // namespace

// Property: the protocol's DBC reads to the same messages and signals as dbc_reader.py.
TEST_CASE("DBC reader matches dbc_reader.py on suspension.dbc", "[replay][dbc]") {
  check_same_as_python(load_dbc(SFTC_SUSPENSION_DBC), load_json(SFTC_SUSPENSION_DBC_JSON));
}

// Property: the same for a DBC with Motorola signals, an extended FD id, a float signal, an empty
// message, value tables and comments over two lines.
TEST_CASE("DBC reader matches dbc_reader.py on the fixture DBC", "[replay][dbc]") {
  const Dbc dbc = load_dbc(SFTC_FIXTURE_DBC);
  check_same_as_python(dbc, load_json(SFTC_FIXTURE_DBC_JSON));
  CHECK(dbc.find(0x18FF0000U, true)->signals[0].value_type == sftc::sil::DbcValueType::kFloat32);
}

// Property: Intel and Motorola fields, signed and unsigned, scale and offset, float.
TEST_CASE("DBC decoding of known payloads", "[replay][dbc]") {
  const Dbc dbc = load_dbc(SFTC_FIXTURE_DBC);
  const auto& mixed = *dbc.find(291, false);
  // Intel12 = 0x234 (bits 0..11); Motorola12 MSB at bit 19: byte2 bits 3..0 then byte3 = 0xFAB
  // (signed: -0x55); MotorolaByte = byte 4; Flag = bit 63.
  const std::uint8_t data[8] = {0x34, 0x02, 0x0F, 0xAB, 0x07, 0, 0, 0x80};
  CHECK(sftc::sil::dbc_physical(mixed.signals[0], data, 8) == 0x234 * 0.5 - 10);
  CHECK(sftc::sil::dbc_physical(mixed.signals[1], data, 8) == -0x55);
  CHECK(sftc::sil::dbc_physical(mixed.signals[2], data, 8) == 107);
  CHECK(sftc::sil::dbc_physical(mixed.signals[3], data, 8) == 1);
  const auto& ext = *dbc.find(0x18FF0000U, true);
  std::uint8_t e[12] = {};
  const float gain = -1.25F;
  std::memcpy(e, &gain, 4);
  e[4] = 200;
  e[5] = 0x30;  // Speed MSB at bit 47: byte 5 then byte 6 = 0x3039 = 12345
  e[6] = 0x39;
  CHECK(sftc::sil::dbc_physical(ext.signals[0], e, 12) == -1.25 * 2 + 0.5);
  CHECK(sftc::sil::dbc_physical(ext.signals[1], e, 12) == 200);
  CHECK(sftc::sil::dbc_physical(ext.signals[2], e, 12) == Approx(123.45).epsilon(1e-15));
}

// Property: decoding through the parsed DBC gives the firmware codec's values (random frames).
TEST_CASE("DBC decoding agrees with the firmware codec", "[replay][dbc]") {
  namespace protocol = sftc::protocol;
  const Dbc dbc = load_dbc(SFTC_SUSPENSION_DBC);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> p(-39e6F, 39e6F), x(-0.49F, 0.49F), v(-1.49F, 1.49F);
  for (int k = 0; k < 200; ++k) {
    protocol::SensorFrame s;
    for (auto& pr : s.pressure_pa) pr = p(rng);
    s.heave_m = x(rng);
    s.pitch_rad = x(rng);
    s.roll_rad = x(rng);
    s.heave_rate_mps = v(rng);
    s.pitch_rate_radps = v(rng);
    s.roll_rate_radps = v(rng);
    auto frame = sftc::app::frame_for(protocol::dbc::kSensors);
    REQUIRE(protocol::encode(s, static_cast<std::uint8_t>(k), frame.data.data(),
                             frame.data.size()) == protocol::CodecStatus::kOk);
    protocol::SensorFrame back;
    std::uint8_t alive = 0;
    REQUIRE(protocol::decode(frame.data.data(), frame.len, back, alive) ==
            protocol::CodecStatus::kOk);
    const auto& m = *dbc.find(protocol::dbc::kSensors.can_id, false);
    const float codec[12] = {0,
                             static_cast<float>(alive),
                             back.pressure_pa[0],
                             back.pressure_pa[1],
                             back.pressure_pa[2],
                             back.pressure_pa[3],
                             back.heave_m,
                             back.pitch_rad,
                             back.roll_rad,
                             back.heave_rate_mps,
                             back.pitch_rate_radps,
                             back.roll_rate_radps};
    for (std::size_t i = 1; i < 12; ++i) {
      INFO(m.signals[i].name);
      CHECK(
          static_cast<float>(sftc::sil::dbc_physical(m.signals[i], frame.data.data(), frame.len)) ==
          Approx(codec[i]).epsilon(1e-6).margin(1e-9));
    }
  }
}

// Property: the exact error for each unsupported or malformed statement, with its line.
TEST_CASE("DBC reader errors name file, line and reason", "[replay][dbc]") {
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ S m0 : 0|8@1+ (1,0) [0|1] \"\" B\n") ==
        "t.dbc:1: message M has multiplexed (mN) signals but no multiplexer (M) signal");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ K M : 0|8@1+ (1,0) [0|1] \"\" B\n SG_ S m0M : 8|8@1+ "
                    "(1,0) [0|1] \"\" B\n") ==
        "t.dbc:3: signal S is m0M: extended multiplexing (a multiplexed multiplexer, SG_MUL_VAL_) "
        "is not supported");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ K M : 0|8@1+ (1,0) [0|1] \"\" B\n SG_ L M : 8|8@1+ "
                    "(1,0) [0|1] \"\" B\n") ==
        "t.dbc:3: message M has two multiplexer signals (K, L): extended multiplexing "
        "(SG_MUL_VAL_) is not supported");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ S x1 : 0|8@1+ (1,0) [0|1] \"\" B\n") ==
        "t.dbc:2: signal S: expected M or mN (multiplexing) or ':', got x1");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ S : 60|8@1+ (1,0) [0|1] \"\" B\n") ==
        "t.dbc:2: signal S (start bit 60, 8 bits) does not fit the 8-byte message M");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ S : 0|8@2+ (1,0) [0|1] \"\" B\n") ==
        "t.dbc:2: byte order must be @0 (Motorola) or @1 (Intel), got '2'");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1;0) [0|1] \"\" B\n") ==
        "t.dbc:2: expected ',', got ';'");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ S : 0|0@1+ (1,0) [0|1] \"\" B\n") ==
        "t.dbc:2: signal S is 0 bits, expected 1..64");
  CHECK(parse_error("SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n") == "t.dbc:1: SG_ before any BO_");
  CHECK(parse_error("BO_ 1 M: 8 A\nBO_ 1 N: 8 A\n") == "t.dbc:2: message id 1 is defined twice");
  CHECK(parse_error("BO_ 2048 M: 8 A\n") ==
        "t.dbc:1: message id 2048 is out of range for a standard id");
  CHECK(parse_error("BO_ 1 M: 65 A\n") == "t.dbc:1: message M is 65 bytes, at most 64 allowed");
  CHECK(parse_error("FOO_ 1;\n") == "t.dbc:1: unknown DBC keyword 'FOO_'");
  CHECK(parse_error("CM_ \"never closed;\n") == "t.dbc:1: string opened here is never closed");
  CHECK(parse_error("CM_ \"x\"\n") == "t.dbc:1: 'CM_' statement has no closing ';'");
  CHECK(parse_error("SG_MUL_VAL_ 1 S M 0-0;\n") ==
        "t.dbc:1: extended multiplexing (SG_MUL_VAL_) is not supported");
  CHECK(parse_error("BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\nSIG_VALTYPE_ 1 S : 1;\n") ==
        "t.dbc:3: SIG_VALTYPE_ 1 of S needs a 32-bit signal (1 float, 2 double)");
}

namespace {
Dbc parse_ok(const std::string& text) {
  std::istringstream in(text);
  Dbc dbc;
  const std::string what = sftc::sil::parse_dbc(in, "t.dbc", dbc);
  INFO(what);
  REQUIRE(what.empty());
  return dbc;
}
}  // namespace

// Property: Vector's VECTOR__INDEPENDENT_SIG_MSG pseudo-message (id 0xC0000000, unassigned
// signals) is skipped with everything that refers to it; the real messages stay.
TEST_CASE("DBC: VECTOR__INDEPENDENT_SIG_MSG is skipped", "[replay][dbc]") {
  const Dbc dbc = parse_ok(
      "BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n"
      "BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\n"
      " SG_ Orphan : 0|16@1+ (1,0) [0|0] \"\" Vector__XXX\n"
      "CM_ SG_ 3221225472 Orphan \"unassigned\";\n"
      "VAL_ 3221225472 Orphan 0 \"off\" 1 \"on\" ;\n"
      "SIG_VALTYPE_ 3221225472 Orphan : 0;\n");
  REQUIRE(dbc.messages.size() == 1);
  CHECK(dbc.messages[0].name == "M");
  CHECK(dbc.warnings.empty());
}

// Property: a VAL_ for a signal its message lacks is a warning naming file and line, not an error.
TEST_CASE("DBC: a dangling VAL_ warns and the DBC is read", "[replay][dbc]") {
  const Dbc dbc = parse_ok("BO_ 1 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\nVAL_ 1 T 0 \"a\";\n");
  REQUIRE(dbc.messages.size() == 1);
  REQUIRE(dbc.warnings.size() == 1);
  CHECK(dbc.warnings[0] == "t.dbc:3: VAL_ for no signal T in message 1 (ignored)");
}

// Property: lines starting with // are comments wherever they appear.
TEST_CASE("DBC: // comment lines are tolerated", "[replay][dbc]") {
  const Dbc dbc = parse_ok(
      "// exported by a tool\nBO_ 1 M: 8 A\n  // a comment; with a quote \"\n"
      " SG_ S : 0|8@1+ (1,0) [0|1] \"\" B\n");
  REQUIRE(dbc.messages.size() == 1);
  CHECK(dbc.messages[0].signals.size() == 1);
}
