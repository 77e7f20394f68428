#pragma once
// Real-time mode of the bus processes: the ECU's and the plant's fixed-rate loops on absolute
// CLOCK_MONOTONIC deadlines (hal/linux/realtime.hpp), and the timing figures they report.
#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

#include "app/ecu_app.hpp"
#include "experiment/simulation.hpp"
#include "hal/linux/pollable_can_port.hpp"
#include "hal/linux/realtime.hpp"

namespace sftc::sil {

using hal::rt::TimingStats;

struct EcuRealtimeOptions {
  std::uint64_t period_us = 1000;
  /// After the deadline, wait (spinning) this long for the cycle's SENSORS frame before running
  /// on the held one (the supervisor counts it as missed).
  std::uint64_t sensor_window_us = 500;  ///< capped at period − spin − 100 us
  /// No frame for this long after the start: stop. Never less than (3 + 50 + 10) periods plus
  /// two ECU_STATUS cycles, so that the supervisor reaches SAFE on the bus first.
  std::uint64_t idle_timeout_us = 50000;
  /// The deadlines fall this long before the SENSORS frames' earliest arrival phase, so that the
  /// loop is awake when the frame comes.
  std::uint64_t lead_us = 60;
  /// Sleep until this long before each deadline, then spin to it. A halted virtual CPU wakes
  /// from a timer hundreds of microseconds late when its host is busy; a spinning one does not.
  std::uint64_t spin_us = 600;
};

struct EcuRealtimeReport {
  TimingStats wake_lateness_us;  ///< actual wake − deadline, per cycle (control-period jitter)
  TimingStats period_us;         ///< between successive wakes
  TimingStats compute_us;        ///< frame drained → command sent
  std::uint64_t cycles = 0;
  std::uint64_t missed_deadlines = 0;  ///< deadlines passed before the loop got to them
  std::uint64_t stale_cycles = 0;      ///< cycles run without that cycle's SENSORS frame
};

/// The ECU's real-time loop: its schedule starts at the first SENSORS frame's arrival; at each
/// deadline it takes the cycle's SENSORS frame (waiting up to the window), runs one control
/// cycle and sends the command. Stops on `stop` or when the plant goes quiet.
void run_ecu_realtime(app::EcuApp& ecu, hal::PollableCanPort& port,
                      const EcuRealtimeOptions& options, const volatile std::sig_atomic_t& stop,
                      EcuRealtimeReport& report);

struct PlantRealtimeOptions {
  std::uint32_t hold_cycles = 3;  ///< periods a missing command is held before the spools close
  std::uint64_t start_delay_us = 100000;
  /// Sleep until this long before each deadline, then spin to it. A halted virtual CPU wakes
  /// from a timer hundreds of microseconds late when its host is busy; a spinning one does not.
  std::uint64_t spin_us = 600;
};

struct PlantRealtimeReport {
  TimingStats wake_lateness_us;
  std::uint64_t commands = 0, missing_commands = 0, rejected = 0;
  std::uint64_t missed_deadlines = 0;
};

/// The plant following the wall clock: at each deadline t_k it integrates [t_{k−1}, t_k] with
/// the commands that arrived in it, each from its receive time on (zero-order hold at the RK4
/// step), then publishes y(t_k) as SENSORS.
RunResult run_plant_realtime(const RunConfig& config, hal::CanPort& port,
                             const PlantRealtimeOptions& options,
                             const volatile std::sig_atomic_t& stop, PlantRealtimeReport& report);

}  // namespace sftc::sil
