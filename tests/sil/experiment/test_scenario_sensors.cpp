// The [sensors] table of scenario files: presets, per-channel overrides, and exact errors.
#include <catch2/catch.hpp>
#include <utility>

#include "experiment/experiment.hpp"
#include "experiment/scenario_file.hpp"

using namespace sftc;

TEST_CASE("A scenario's [sensors] preset and channel tables set the sensor model", "[scenario]") {
  // Property: preset = datasheet loads the datasheet set; a channel table then overrides it.
  const auto sf = sil::parse_scenario_text(
      "[sensors]\npreset = \"datasheet\"\n[sensors.pressure_rr]\nnoise_sigma = 2e4\nbias = -3e3\n"
      "delay_samples = 2\nbandwidth_hz = 500.0\n",
      "s.toml");
  const auto& ch = sf.scenario.sensors.channel;
  CHECK(ch[7].noise_sigma == plant::datasheet_sensors().channel[7].noise_sigma);
  CHECK(ch[2].noise_sigma == 2e4);
  CHECK(ch[2].bias == -3e3);
  CHECK(ch[2].delay_samples == 2);
  CHECK(ch[2].bandwidth_hz == 500.0);
  CHECK_FALSE(sil::parse_scenario_text("name = \"x\"\n", "s.toml").scenario.sensors.enabled());
}

TEST_CASE("Bad [sensors] entries are refused with file, line and the expected form", "[scenario]") {
  // Property: each mistake names file:line:column, the key and what was expected.
  REQUIRE_THROWS_WITH(
      sil::parse_scenario_text("[sensors]\npreset = \"noisy\"\n", "s.toml"),
      "s.toml:2:10: 'sensors.preset' must be \"off\" or \"datasheet\", got 'noisy'");
  REQUIRE_THROWS_WITH(sil::parse_scenario_text("[sensors.roll]\nnoise_sigma = -1.0\n", "s.toml"),
                      "s.toml:2:15: 'sensors.roll.noise_sigma' must be a number >= 0 (SI unit of "
                      "the channel), got -1");
  REQUIRE_THROWS_WITH(
      sil::parse_scenario_text("[sensors.heave]\ndelay_samples = 99\n", "s.toml"),
      "s.toml:2:17: 'sensors.heave.delay_samples' must be an integer in [0, 16], got 99");
  REQUIRE_THROWS_WITH(sil::parse_scenario_text("[sensors.heave]\ngain = 1.0\n", "s.toml"),
                      Catch::StartsWith("s.toml:2:1: unknown key 'sensors.heave.gain'"));
  REQUIRE_THROWS_WITH(sil::parse_scenario_text("[sensors.yaw_rate]\nbias = 1.0\n", "s.toml"),
                      Catch::StartsWith("s.toml:1:10: unknown key 'sensors.yaw_rate'"));
}

TEST_CASE("The passive-term observer refuses a bandwidth its discretization cannot hold",
          "[scenario]") {
  // Property: negative or ω·T ≥ 0.8 is an input error naming the key and the limit; 40 Hz is fine.
  double period_s = 1e-3;
  CHECK_NOTHROW(
      sil::make_controller_params("apid-smc", 1.0 / 30.0, period_s, {{"passive_observer", "40"}}));
  REQUIRE_THROWS_WITH(
      sil::make_controller_params("apid-smc", 1.0 / 30.0, period_s, {{"passive_observer", "200"}}),
      Catch::StartsWith("'passive_observer' must be >= 0 Hz and below 0.8/(2*pi*period) = 127.3"));
  REQUIRE_THROWS_WITH(
      sil::make_controller_params("apid-smc", 1.0 / 30.0, period_s, {{"passive_observer", "-1"}}),
      Catch::EndsWith("got -1"));
}

TEST_CASE("The fault estimate's source is chosen by name and a wrong one is named", "[scenario]") {
  // Property: --set faults.source takes residual, actuator-model, both or model-led; another value
  // is an input error that lists the four.
  double period_s = 1e-3;  // make_controller_params may round it to the controller's
  using sftc::fw::EffectivenessSource;
  const std::pair<const char*, EffectivenessSource> names[] = {
      {"residual", EffectivenessSource::kResidual},
      {"actuator-model", EffectivenessSource::kActuatorModel},
      {"both", EffectivenessSource::kBoth},
      {"model-led", EffectivenessSource::kModelLed}};
  for (const auto& [name, source] : names) {
    CHECK(sil::make_controller_params("apid-smc", 1.0 / 30.0, period_s, {{"faults.source", name}})
              .faults.source == source);
  }
  REQUIRE_THROWS_WITH(
      sil::make_controller_params("apid-smc", 1.0 / 30.0, period_s, {{"faults.source", "model"}}),
      Catch::Contains(
          "'faults.source' expects residual, actuator-model, both or model-led, got 'model'"));
}
