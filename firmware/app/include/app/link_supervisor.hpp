#pragma once
// What the ECU does with bad input (README "Degradation"): per control cycle it learns, for each
// sensor frame, whether a good frame (CRC, counter, range and deadline all passed) arrived. A frame
// that misses its cycle is held for at most `hold_cycles`; past that the ECU is DEGRADED
// (adaptation frozen, control on held values); past `hold_cycles + degraded_cycles` it is SAFE
// (spools commanded closed). ACTIVE again after `recover_cycles` consecutive cycles in which every
// frame was good; INIT until that has happened once. Stale data cannot be used by accident: a
// received value lives in an AgedValue, whose only reader names the oldest age it accepts
// (ODrive OutputPort style), and the supervisor says which age its mode allows.
#include <array>
#include <cstddef>
#include <cstdint>

#include "protocol/ecu_mode.hpp"

namespace sftc::app {

using protocol::EcuMode;

enum class Freshness : std::uint8_t {
  kFresh,    ///< a good frame this cycle
  kHeld,     ///< the last good value, at most hold_cycles old
  kExpired,  ///< older than hold_cycles (or never received)
};

struct SupervisorConfig {
  std::uint16_t hold_cycles = 3;       ///< N: cycles a missing frame's last value may stand in
  std::uint16_t degraded_cycles = 50;  ///< cycles in DEGRADED before SAFE
  std::uint16_t recover_cycles = 10;   ///< M: consecutive all-good cycles back to ACTIVE
  std::uint16_t init_cycles = 1;       ///< all-good cycles that end INIT at start-up
};

/// A received value and its age in control cycles. The value is read only through
/// `no_older_than`, so every use says how stale it may be.
template <typename T>
class AgedValue {
 public:
  void write(const T& value) {
    value_ = value;
    age_cycles_ = 0;
  }
  /// Ends a control cycle: the value is one cycle older.
  void end_cycle() {
    if (age_cycles_ < kNever) ++age_cycles_;
  }
  /// Written in the current cycle.
  bool fresh() const { return age_cycles_ == 0; }
  /// The value when at most `max_age_cycles` old, else nullptr (also when never written).
  const T* no_older_than(std::uint32_t max_age_cycles) const {
    return age_cycles_ <= max_age_cycles ? &value_ : nullptr;
  }

 private:
  static constexpr std::uint32_t kNever = 0xFFFFFFFFU;
  T value_{};
  std::uint32_t age_cycles_ = kNever;
};

template <std::size_t kFrames>
class LinkSupervisor {
 public:
  explicit LinkSupervisor(const SupervisorConfig& cfg = {}) : cfg_(cfg) { reset(); }

  void reset() {
    missed_.fill(kNeverReceived);
    good_streak_ = 0;
    mode_ = EcuMode::kInit;
  }

  /// One control cycle; good[i] = frame i arrived valid within its deadline this cycle.
  EcuMode update(const std::array<bool, kFrames>& good) {
    std::uint32_t worst_missed = 0;
    bool all_good = true;
    for (std::size_t i = 0; i < kFrames; ++i) {
      if (good[i]) {
        missed_[i] = 0;
      } else {
        all_good = false;
        if (missed_[i] < kNeverReceived) ++missed_[i];
      }
      if (missed_[i] > worst_missed) worst_missed = missed_[i];
    }
    good_streak_ = all_good ? good_streak_ + 1U : 0U;

    const std::uint32_t needed = mode_ == EcuMode::kInit ? cfg_.init_cycles : cfg_.recover_cycles;
    if (good_streak_ >= needed) {
      mode_ = EcuMode::kActive;
    } else if (mode_ != EcuMode::kInit) {
      const std::uint32_t safe_after = std::uint32_t{cfg_.hold_cycles} + cfg_.degraded_cycles;
      if (worst_missed > safe_after) {
        mode_ = EcuMode::kSafe;
      } else if (worst_missed > cfg_.hold_cycles && mode_ != EcuMode::kSafe) {
        mode_ = EcuMode::kDegraded;
      }
    }
    return mode_;
  }

  EcuMode mode() const { return mode_; }
  Freshness freshness(std::size_t frame) const {
    if (missed_[frame] == 0) return Freshness::kFresh;
    return missed_[frame] <= cfg_.hold_cycles ? Freshness::kHeld : Freshness::kExpired;
  }
  /// Adaptation runs only on fresh data in ACTIVE.
  bool adaptation_allowed() const { return mode_ == EcuMode::kActive; }
  /// The spools are commanded closed unless ACTIVE or DEGRADED.
  bool control_allowed() const { return mode_ == EcuMode::kActive || mode_ == EcuMode::kDegraded; }
  /// The oldest sample control may run on [cycles]: held values in ACTIVE, then DEGRADED's.
  std::uint32_t usable_age_cycles() const {
    return std::uint32_t{cfg_.hold_cycles} + cfg_.degraded_cycles;
  }

 private:
  static constexpr std::uint32_t kNeverReceived = 0xFFFFFFFFU;
  SupervisorConfig cfg_;
  std::array<std::uint32_t, kFrames> missed_{};
  std::uint32_t good_streak_ = 0;
  EcuMode mode_ = EcuMode::kInit;
};

}  // namespace sftc::app
