// Frame codec round trips (protocol/messages.hpp): every frame at min, max, zero and random
// in-range values; range, length and non-finite handling.
#include <array>
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <random>

#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"
#include "protocol/signal.hpp"

namespace {

using sftc::protocol::CodecStatus;
using sftc::protocol::SignalDescriptor;
namespace dbc = sftc::protocol::dbc;
namespace proto = sftc::protocol;

constexpr int kRandomSamples = 1000;
constexpr std::uint32_t kSeed = 20261214U;
constexpr std::size_t kSensorValues = 10;

/// Quantization is at most half a step; float arithmetic in encode/decode adds a few ulp of the
/// value (4 ulp allowed: one each for the division, the product, and the two conversions).
double tolerance(const SignalDescriptor& signal, double value) {
  return 0.5 * signal.scale + 4.0 * static_cast<double>(FLT_EPSILON) * std::fabs(value);
}

std::array<float, kSensorValues> sensor_values(const proto::SensorFrame& frame) {
  return {frame.pressure_pa[0],   frame.pressure_pa[1], frame.pressure_pa[2], frame.pressure_pa[3],
          frame.heave_m,          frame.pitch_rad,      frame.roll_rad,       frame.heave_rate_mps,
          frame.pitch_rate_radps, frame.roll_rate_radps};
}

proto::SensorFrame sensor_frame(const std::array<float, kSensorValues>& v) {
  proto::SensorFrame frame;
  frame.pressure_pa = {v[0], v[1], v[2], v[3]};
  frame.heave_m = v[4];
  frame.pitch_rad = v[5];
  frame.roll_rad = v[6];
  frame.heave_rate_mps = v[7];
  frame.pitch_rate_radps = v[8];
  frame.roll_rate_radps = v[9];
  return frame;
}

/// The sensor frame's physical signals, in struct order (table entries 2..11).
const SignalDescriptor& sensor_signal(std::size_t i) {
  return dbc::kSensorSignals[dbc::sensor_signal::kPressureFr + i];
}

void check_sensor_round_trip(const std::array<float, kSensorValues>& values, std::uint8_t alive) {
  std::uint8_t payload[dbc::kSensors.length_bytes] = {};
  REQUIRE(proto::encode(sensor_frame(values), alive, payload) == CodecStatus::kOk);
  proto::SensorFrame decoded;
  std::uint8_t decoded_alive = 0;
  REQUIRE(proto::decode(payload, sizeof payload, decoded, decoded_alive) == CodecStatus::kOk);
  CHECK(decoded_alive == (alive & 0x0FU));
  const auto out = sensor_values(decoded);
  for (std::size_t i = 0; i < kSensorValues; ++i) {
    INFO(sensor_signal(i).name << " = " << values[i]);
    CHECK(std::fabs(static_cast<double>(out[i]) - static_cast<double>(values[i])) <=
          tolerance(sensor_signal(i), static_cast<double>(values[i])));
  }
}

}  // namespace

TEST_CASE("sensor frame round-trips min, max, zero and random values within half a step") {
  // Property: decode(encode(y)) = y to within half a resolution step for every in-range y.
  std::array<float, kSensorValues> lows{};
  std::array<float, kSensorValues> highs{};
  for (std::size_t i = 0; i < kSensorValues; ++i) {
    lows[i] = static_cast<float>(sensor_signal(i).min);
    highs[i] = static_cast<float>(sensor_signal(i).max);
  }
  check_sensor_round_trip(lows, 0);
  check_sensor_round_trip(highs, 15);
  check_sensor_round_trip(std::array<float, kSensorValues>{}, 7);

  std::mt19937 rng(kSeed);
  for (int n = 0; n < kRandomSamples; ++n) {
    std::array<float, kSensorValues> values{};
    for (std::size_t i = 0; i < kSensorValues; ++i) {
      std::uniform_real_distribution<double> in_range(sensor_signal(i).min, sensor_signal(i).max);
      values[i] = static_cast<float>(in_range(rng));
    }
    check_sensor_round_trip(values, static_cast<std::uint8_t>(n));
  }
}

TEST_CASE("valve command frame round-trips min, max, zero and random spools within half a step") {
  // Property: as for the sensors, for the four spool commands.
  const SignalDescriptor& spool = dbc::kValveCommandSignals[dbc::command_signal::kSpoolFr];
  const auto low = static_cast<float>(spool.min);
  const auto high = static_cast<float>(spool.max);
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> in_range(spool.min, spool.max);
  std::array<std::array<float, 4>, kRandomSamples + 3> cases{};
  cases[0] = {low, low, low, low};
  cases[1] = {high, high, high, high};
  cases[2] = {0.0F, 0.0F, 0.0F, 0.0F};
  for (std::size_t n = 3; n < cases.size(); ++n) {
    for (float& value : cases[n]) value = static_cast<float>(in_range(rng));
  }
  for (const auto& spools : cases) {
    proto::ValveCommandFrame command;
    command.spool_cmd_m = spools;
    std::uint8_t payload[dbc::kValveCommand.length_bytes] = {};
    REQUIRE(proto::encode(command, 3, payload) == CodecStatus::kOk);
    proto::ValveCommandFrame decoded;
    std::uint8_t alive = 0;
    REQUIRE(proto::decode(payload, sizeof payload, decoded, alive) == CodecStatus::kOk);
    for (std::size_t corner = 0; corner < proto::kCorners; ++corner) {
      const SignalDescriptor& signal =
          dbc::kValveCommandSignals[dbc::command_signal::kSpoolFr + corner];
      CHECK(std::fabs(static_cast<double>(decoded.spool_cmd_m[corner]) -
                      static_cast<double>(spools[corner])) <=
            tolerance(signal, static_cast<double>(spools[corner])));
    }
  }
}

TEST_CASE(
    "ECU status frame round-trips mode, flags, counters exactly and rho-hat within half a step") {
  // Property: integer signals are exact; ρ̂ is quantized to 0.001.
  const SignalDescriptor& rho = dbc::kEcuStatusSignals[dbc::status_signal::kEffectivenessFr];
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> in_range(rho.min, rho.max);
  std::uniform_int_distribution<int> mode(0, 3);
  std::uniform_int_distribution<int> word(0, 65535);
  for (int n = 0; n < kRandomSamples; ++n) {
    proto::EcuStatusFrame status;
    status.mode = static_cast<sftc::protocol::EcuMode>(mode(rng));
    status.fault_flags = static_cast<std::uint16_t>(n == 0 ? 0 : (n == 1 ? 65535 : word(rng)));
    status.rejected_frames = static_cast<std::uint16_t>(word(rng));
    for (float& value : status.effectiveness) {
      value = n == 0 ? 0.0F : (n == 1 ? 1.0F : static_cast<float>(in_range(rng)));
    }
    std::uint8_t payload[dbc::kEcuStatus.length_bytes] = {};
    REQUIRE(proto::encode(status, static_cast<std::uint8_t>(n), payload) == CodecStatus::kOk);
    proto::EcuStatusFrame decoded;
    std::uint8_t alive = 0;
    REQUIRE(proto::decode(payload, sizeof payload, decoded, alive) == CodecStatus::kOk);
    CHECK(decoded.mode == status.mode);
    CHECK(decoded.fault_flags == status.fault_flags);
    CHECK(decoded.rejected_frames == status.rejected_frames);
    for (std::size_t corner = 0; corner < proto::kCorners; ++corner) {
      CHECK(std::fabs(static_cast<double>(decoded.effectiveness[corner]) -
                      static_cast<double>(status.effectiveness[corner])) <=
            tolerance(rho, static_cast<double>(status.effectiveness[corner])));
    }
  }
}

TEST_CASE("valve command frame carries each corner's bypass bit on its own, spools unchanged") {
  // Property: every one of the 16 bypass patterns decodes to itself, next to full-scale spools
  // that decode as they do without bypass bits (the bits share no raw field with the spools).
  const std::array<float, 4> spools{0.01F, -0.01F, 0.02F, -0.02F};
  proto::ValveCommandFrame plain;
  plain.spool_cmd_m = spools;
  std::uint8_t plain_payload[dbc::kValveCommand.length_bytes] = {};
  REQUIRE(proto::encode(plain, 5, plain_payload) == CodecStatus::kOk);
  proto::ValveCommandFrame plain_decoded;
  std::uint8_t alive = 0;
  REQUIRE(proto::decode(plain_payload, sizeof plain_payload, plain_decoded, alive) ==
          CodecStatus::kOk);
  for (unsigned pattern = 0; pattern < 16U; ++pattern) {
    proto::ValveCommandFrame command;
    command.spool_cmd_m = spools;
    for (std::size_t corner = 0; corner < proto::kCorners; ++corner) {
      command.bypass_open[corner] = ((pattern >> corner) & 1U) != 0U;
    }
    std::uint8_t payload[dbc::kValveCommand.length_bytes] = {};
    REQUIRE(proto::encode(command, 5, payload) == CodecStatus::kOk);
    proto::ValveCommandFrame decoded;
    REQUIRE(proto::decode(payload, sizeof payload, decoded, alive) == CodecStatus::kOk);
    CHECK(decoded.bypass_open == command.bypass_open);
    CHECK(decoded.spool_cmd_m == plain_decoded.spool_cmd_m);
    // Bits 64..67 in byte 8, low nibble.
    CHECK(payload[8] == pattern);
  }
}

TEST_CASE("sync frame round-trips the step counter exactly over its full range") {
  // Property: 0, 1 and 2^32 − 1 survive unchanged (no float on the way).
  for (const std::uint32_t step : {0U, 1U, 123456789U, 4294967295U}) {
    std::uint8_t payload[dbc::kSync.length_bytes] = {};
    REQUIRE(proto::encode(proto::SyncFrame{step}, 1, payload) == CodecStatus::kOk);
    proto::SyncFrame decoded;
    std::uint8_t alive = 0;
    REQUIRE(proto::decode(payload, sizeof payload, decoded, alive) == CodecStatus::kOk);
    CHECK(decoded.step == step);
  }
}

TEST_CASE("encode flags a value beyond its range and sends it clamped") {
  // Property: 1 kPa above +40 MPa is kOutOfRange; the frame still carries the nearest valid
  // value (+40 MPa), so a caller that sends it anyway sends something sane.
  proto::SensorFrame frame;
  frame.pressure_pa[2] = 40.001e6F;
  std::uint8_t payload[dbc::kSensors.length_bytes] = {};
  CHECK(proto::encode(frame, 0, payload) == CodecStatus::kOutOfRange);
  proto::SensorFrame decoded;
  std::uint8_t alive = 0;
  REQUIRE(proto::decode(payload, sizeof payload, decoded, alive) == CodecStatus::kOk);
  CHECK(decoded.pressure_pa[2] == 40.0e6F);
}

TEST_CASE("encode flags non-finite values") {
  // Property: NaN and ±Inf are never silently sent as numbers.
  proto::ValveCommandFrame command;
  command.spool_cmd_m[1] = std::nanf("");
  std::uint8_t payload[dbc::kValveCommand.length_bytes] = {};
  CHECK(proto::encode(command, 0, payload) == CodecStatus::kOutOfRange);
  command.spool_cmd_m[1] = INFINITY;
  CHECK(proto::encode(command, 0, payload) == CodecStatus::kOutOfRange);
}

TEST_CASE("decode flags a raw value outside the valid range") {
  // Property: a frame with a good CRC but a raw heave one step above +0.5 m is kOutOfRange
  // (the semantic fault a CRC-recomputing injector produces), with the value still reported.
  const SignalDescriptor& heave = dbc::kSensorSignals[dbc::sensor_signal::kHeave];
  std::uint8_t payload[dbc::kSensors.length_bytes] = {};
  REQUIRE(proto::write_raw(heave, proto::raw_max(heave) + 1, payload, sizeof payload));
  REQUIRE(proto::e2e_protect(dbc::kSensors.data_id, 5, payload, sizeof payload));
  proto::SensorFrame decoded;
  std::uint8_t alive = 0;
  CHECK(proto::decode(payload, sizeof payload, decoded, alive) == CodecStatus::kOutOfRange);
  CHECK(decoded.heave_m > 0.5F);
  CHECK(alive == 5);
}

TEST_CASE("decode reads an undefined ECU mode as SAFE and flags it") {
  // Property: mode raw 9 (no VAL_ entry) → kOutOfRange, and the conservative reading.
  const SignalDescriptor& mode = dbc::kEcuStatusSignals[dbc::status_signal::kMode];
  std::uint8_t payload[dbc::kEcuStatus.length_bytes] = {};
  REQUIRE(proto::write_raw(mode, 9, payload, sizeof payload));
  REQUIRE(proto::e2e_protect(dbc::kEcuStatus.data_id, 0, payload, sizeof payload));
  proto::EcuStatusFrame decoded;
  std::uint8_t alive = 0;
  CHECK(proto::decode(payload, sizeof payload, decoded, alive) == CodecStatus::kOutOfRange);
  CHECK(decoded.mode == sftc::protocol::EcuMode::kSafe);
}

TEST_CASE("decode rejects a payload of the wrong length") {
  // Property: the DBC length is exact (CAN FD lengths are exact, no padding is accepted).
  std::uint8_t payload[dbc::kSensors.length_bytes] = {};
  REQUIRE(proto::encode(proto::SensorFrame{}, 0, payload) == CodecStatus::kOk);
  proto::SensorFrame decoded;
  std::uint8_t alive = 0;
  CHECK(proto::decode(payload, sizeof payload - 1U, decoded, alive) == CodecStatus::kBadLength);
  CHECK(proto::decode(nullptr, sizeof payload, decoded, alive) == CodecStatus::kBadLength);
}

TEST_CASE("encode sends unused bits as zero") {
  // Property: the status frame's last byte, the sync frame's bits 12..15 and the valve command's
  // bits 68..95 carry no signal and are 0, so a frame's bytes depend only on its values
  // (deterministic logs).
  proto::EcuStatusFrame status;
  status.fault_flags = 0xFFFFU;
  status.rejected_frames = 0xFFFFU;
  std::uint8_t payload[dbc::kEcuStatus.length_bytes];
  for (auto& byte : payload) byte = 0xAAU;
  REQUIRE(proto::encode(status, 15, payload) == CodecStatus::kOk);
  CHECK(payload[11] == 0U);
  std::uint8_t sync[dbc::kSync.length_bytes];
  for (auto& byte : sync) byte = 0xAAU;
  REQUIRE(proto::encode(proto::SyncFrame{0xFFFFFFFFU}, 15, sync) == CodecStatus::kOk);
  CHECK((sync[1] & 0xF0U) == 0U);
  // The valve command's bits 68..95 (after the bypass bits) carry nothing either.
  proto::ValveCommandFrame command;
  command.bypass_open = {true, true, true, true};
  std::uint8_t valve[dbc::kValveCommand.length_bytes];
  for (auto& byte : valve) byte = 0xAAU;
  REQUIRE(proto::encode(command, 15, valve) == CodecStatus::kOk);
  CHECK(valve[8] == 0x0FU);
  CHECK(valve[9] == 0U);
  CHECK(valve[10] == 0U);
  CHECK(valve[11] == 0U);
}

TEST_CASE("encode into a larger CAN buffer fills only the frame and refuses a short one") {
  // Property: the pointer form serves hal::CanFrame::data (64 bytes): bytes past the frame are
  // left alone, and the result decodes; a buffer shorter than the frame is kBadLength.
  std::array<std::uint8_t, 64> buffer{};
  buffer.fill(0xAAU);
  proto::ValveCommandFrame command;
  command.spool_cmd_m = {0.001F, 0.0F, -0.001F, 0.0095F};
  REQUIRE(proto::encode(command, 4, buffer.data(), buffer.size()) == CodecStatus::kOk);
  CHECK(buffer[dbc::kValveCommand.length_bytes] == 0xAAU);
  proto::ValveCommandFrame decoded;
  std::uint8_t alive = 0;
  CHECK(proto::decode(buffer.data(), dbc::kValveCommand.length_bytes, decoded, alive) ==
        CodecStatus::kOk);
  CHECK(alive == 4);
  CHECK(proto::encode(command, 4, buffer.data(), dbc::kValveCommand.length_bytes - 1U) ==
        CodecStatus::kBadLength);
}
