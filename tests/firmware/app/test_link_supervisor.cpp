// The ECU's degradation state machine (app/link_supervisor.hpp).
#include <catch2/catch.hpp>

#include "app/link_supervisor.hpp"

namespace {

using sftc::app::Freshness;
using sftc::app::SupervisorConfig;
using sftc::protocol::EcuMode;
using Supervisor = sftc::app::LinkSupervisor<3>;

constexpr std::array<bool, 3> kAllGood{true, true, true};
constexpr std::array<bool, 3> kSecondMissing{true, false, true};
constexpr SupervisorConfig kCfg{3, 5, 4, 2};  // N = 3 held, 5 degraded, M = 4, INIT 2

Supervisor active_supervisor() {
  Supervisor s(kCfg);
  for (int k = 0; k < kCfg.init_cycles; ++k) s.update(kAllGood);
  return s;
}

}  // namespace

// Property: the ECU stays in INIT until init_cycles consecutive cycles had every frame good.
TEST_CASE("Supervisor leaves INIT only after its start-up good cycles", "[supervisor]") {
  Supervisor s(kCfg);
  for (int k = 0; k + 1 < kCfg.init_cycles; ++k) CHECK(s.update(kAllGood) == EcuMode::kInit);
  CHECK(s.update(kAllGood) == EcuMode::kActive);
}

// Property: in INIT a missing frame never makes the ECU command (no DEGRADED before first ACTIVE).
TEST_CASE("Supervisor in INIT stays INIT on missing frames", "[supervisor]") {
  Supervisor s(kCfg);
  for (int k = 0; k < 100; ++k) CHECK(s.update(kSecondMissing) == EcuMode::kInit);
  CHECK_FALSE(s.control_allowed());
}

// Property: a frame missing for up to N cycles is held and the ECU stays ACTIVE.
TEST_CASE("Supervisor holds a missing frame for N cycles while ACTIVE", "[supervisor]") {
  Supervisor s = active_supervisor();
  for (int k = 0; k < kCfg.hold_cycles; ++k) {
    CHECK(s.update(kSecondMissing) == EcuMode::kActive);
    CHECK(s.freshness(1) == Freshness::kHeld);
    CHECK(s.freshness(0) == Freshness::kFresh);
  }
}

// Property: missing for more than N cycles → DEGRADED with adaptation frozen but control on.
TEST_CASE("Supervisor degrades after N missed cycles and freezes adaptation", "[supervisor]") {
  Supervisor s = active_supervisor();
  for (int k = 0; k <= kCfg.hold_cycles; ++k) s.update(kSecondMissing);
  CHECK(s.mode() == EcuMode::kDegraded);
  CHECK(s.freshness(1) == Freshness::kExpired);
  CHECK_FALSE(s.adaptation_allowed());
  CHECK(s.control_allowed());
}

// Property: missing for more than N + D cycles → SAFE (spools closed).
TEST_CASE("Supervisor goes SAFE after the degraded budget", "[supervisor]") {
  Supervisor s = active_supervisor();
  for (int k = 0; k < kCfg.hold_cycles + kCfg.degraded_cycles; ++k) s.update(kSecondMissing);
  CHECK(s.mode() == EcuMode::kDegraded);
  CHECK(s.update(kSecondMissing) == EcuMode::kSafe);
  CHECK_FALSE(s.control_allowed());
}

// Property: SAFE and DEGRADED return to ACTIVE only after M consecutive all-good cycles.
TEST_CASE("Supervisor recovers to ACTIVE after M good cycles", "[supervisor]") {
  Supervisor s = active_supervisor();
  for (int k = 0; k < 20; ++k) s.update(kSecondMissing);
  REQUIRE(s.mode() == EcuMode::kSafe);
  for (int k = 0; k + 1 < kCfg.recover_cycles; ++k) CHECK(s.update(kAllGood) == EcuMode::kSafe);
  CHECK(s.update(kAllGood) == EcuMode::kActive);
}

// Property: an intermittent bad frame resets the good streak, so flapping input cannot recover.
TEST_CASE("Supervisor does not recover on alternating good and bad cycles", "[supervisor]") {
  Supervisor s = active_supervisor();
  for (int k = 0; k < 20; ++k) s.update(kSecondMissing);
  for (int k = 0; k < 40; ++k) s.update(k % 2 == 0 ? kAllGood : kSecondMissing);
  CHECK(s.mode() == EcuMode::kSafe);
}
