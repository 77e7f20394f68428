// The codec's constexpr tables (protocol/suspension_dbc.hpp) against the parsed DBC
// (sil/protocol/suspension.dbc via dbc_reader.py, JSON generated at build time).
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "control/controller.hpp"
#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"
#include "protocol/suspension_dbc.hpp"

namespace {

using sftc::protocol::ByteOrder;
using sftc::protocol::FrameDescriptor;
using sftc::protocol::SignalDescriptor;
namespace dbc = sftc::protocol::dbc;

// The DBC prints scales such as 0.000001 in decimal; both sides parse them to the nearest double,
// so they agree to a few ulp. 1e-12 relative is far below any resolution in the protocol.
constexpr double kRelativeTolerance = 1e-12;

nlohmann::json load_dbc() {
  std::ifstream file(SFTC_DBC_JSON);
  REQUIRE(file.good());
  return nlohmann::json::parse(file);
}

const nlohmann::json* find_by_name(const nlohmann::json& list, const std::string& name) {
  for (const auto& item : list) {
    if (item.at("name") == name) return &item;
  }
  return nullptr;
}

void require_same_signal(const SignalDescriptor& codec, const nlohmann::json& parsed) {
  INFO("signal " << codec.name);
  CHECK(parsed.at("start_bit").get<int>() == codec.start_bit);
  CHECK(parsed.at("length").get<int>() == codec.length_bits);
  CHECK(parsed.at("byte_order").get<std::string>() ==
        (codec.byte_order == ByteOrder::kLittleEndian ? "little_endian" : "big_endian"));
  CHECK(parsed.at("signed").get<bool>() == codec.is_signed);
  CHECK(parsed.at("scale").get<double>() == Approx(codec.scale).epsilon(kRelativeTolerance));
  CHECK(parsed.at("offset").get<double>() == Approx(codec.offset).margin(kRelativeTolerance));
  CHECK(parsed.at("min").get<double>() == Approx(codec.min).epsilon(kRelativeTolerance));
  CHECK(parsed.at("max").get<double>() == Approx(codec.max).epsilon(kRelativeTolerance));
  CHECK(parsed.at("unit").get<std::string>() == codec.unit);
}

}  // namespace

TEST_CASE("every codec frame and signal matches the DBC") {
  // Property: the DBC is the single source of truth; the hand-written tables equal it field by
  // field, and neither side has a frame or signal the other lacks.
  const nlohmann::json database = load_dbc();
  const auto& messages = database.at("messages");
  REQUIRE(messages.size() == dbc::kFrames.size());
  for (const FrameDescriptor& frame : dbc::kFrames) {
    INFO("frame " << frame.name);
    const nlohmann::json* message = find_by_name(messages, frame.name);
    REQUIRE(message != nullptr);
    CHECK(message->at("id").get<std::uint32_t>() == frame.can_id);
    CHECK_FALSE(message->at("extended").get<bool>());
    CHECK(message->at("length").get<int>() == frame.length_bytes);
    CHECK(message->at("cycle_time_ms").get<int>() == frame.cycle_time_ms);
    CHECK(message->at("attributes").at("E2EDataID").get<int>() == frame.data_id);
    CHECK(message->at("fd").get<bool>() == frame.is_fd);
    const auto& signals = message->at("signals");
    REQUIRE(signals.size() == frame.signal_count);
    for (std::size_t i = 0; i < frame.signal_count; ++i) {
      const nlohmann::json* parsed = find_by_name(signals, frame.signals[i].name);
      REQUIRE(parsed != nullptr);
      require_same_signal(frame.signals[i], *parsed);
    }
  }
}

TEST_CASE("the DBC declares a CAN FD bus at 500 kbit/s arbitration and 2 Mbit/s data") {
  // Property: the bit rates the bus-load budget was computed for are the DBC's own.
  const nlohmann::json database = load_dbc();
  const auto& attributes = database.at("attributes");
  CHECK(attributes.at("BusType").get<std::string>() == "CAN FD");
  CHECK(attributes.at("Baudrate").get<int>() == 500000);
  CHECK(attributes.at("BaudrateCANFD").get<int>() == 2000000);
}

TEST_CASE("the ECU mode value table matches the firmware's EcuMode") {
  // Property: VAL_ STS_Mode names each EcuMode value, and nothing else.
  const nlohmann::json database = load_dbc();
  const nlohmann::json* status = find_by_name(database.at("messages"), dbc::kEcuStatus.name);
  REQUIRE(status != nullptr);
  const nlohmann::json* mode = find_by_name(status->at("signals"), "STS_Mode");
  REQUIRE(mode != nullptr);
  const nlohmann::json expected = {
      {"0", "INIT"}, {"1", "ACTIVE"}, {"2", "DEGRADED"}, {"3", "SAFE"}};
  CHECK(mode->at("values") == expected);
  CHECK(static_cast<int>(sftc::protocol::EcuMode::kInit) == 0);
  CHECK(static_cast<int>(sftc::protocol::EcuMode::kActive) == 1);
  CHECK(static_cast<int>(sftc::protocol::EcuMode::kDegraded) == 2);
  CHECK(static_cast<int>(sftc::protocol::EcuMode::kSafe) == 3);
}

TEST_CASE("every frame starts with the E2E CRC byte and alive counter nibble") {
  // Property: the E2E layout the codec assumes (CRC in byte 0, counter in bits 8..11) is what
  // each frame's first two DBC signals say.
  for (const FrameDescriptor& frame : dbc::kFrames) {
    INFO("frame " << frame.name);
    REQUIRE(frame.signal_count >= 2U);
    CHECK(frame.signals[0].start_bit == sftc::protocol::kE2eCrcByte * 8U);
    CHECK(frame.signals[0].length_bits == 8U);
    CHECK(frame.signals[1].start_bit == sftc::protocol::kE2eCounterStartBit);
    CHECK(frame.signals[1].length_bits == sftc::protocol::kE2eCounterLengthBits);
  }
}

TEST_CASE("signals of a frame fit its payload and do not overlap") {
  // Property: each payload bit belongs to at most one signal, and all lie within the length.
  for (const FrameDescriptor& frame : dbc::kFrames) {
    INFO("frame " << frame.name);
    std::uint64_t used[8] = {};  // 512 bits: the largest CAN FD payload
    for (std::size_t s = 0; s < frame.signal_count; ++s) {
      const SignalDescriptor& signal = frame.signals[s];
      INFO("signal " << signal.name);
      REQUIRE(signal.start_bit + signal.length_bits <= frame.length_bytes * 8U);
      for (unsigned bit = signal.start_bit; bit < signal.start_bit + signal.length_bits; ++bit) {
        const std::uint64_t mask = std::uint64_t{1} << (bit % 64U);
        CHECK((used[bit / 64U] & mask) == 0U);
        used[bit / 64U] |= mask;
      }
    }
  }
}

TEST_CASE("status fault bits 0 to 2 are the firmware core's status flags") {
  // Property: the controller's flags can be copied into STS_FaultFlags unchanged.
  CHECK(sftc::protocol::kFaultInputRejected == sftc::fw::kInputRejected);
  CHECK(sftc::protocol::kFaultSpoolSaturated == sftc::fw::kSpoolSaturated);
  CHECK(sftc::protocol::kFaultCornerWeak == sftc::fw::kCornerWeak);
}
