#pragma once
// The plant's side of the bus in lockstep: each control period it publishes y(t_k) as SENSORS and
// then SYNC(k), waits for that cycle's VALVE_CMD (alive counter = k mod 16), and returns the
// command to apply. A missing command: the last one is held for `hold_cycles`, then the spools
// close and, by default, the bypass valves open (a plant without them ignores that); with
// `open_bypass_on_timeout` false the bypasses close too (hold-then-close, the locked struts).
#include <cstdint>
#include <functional>

#include "experiment/simulation.hpp"
#include "hal/can_port.hpp"
#include "plant/plant.hpp"
#include "protocol/e2e.hpp"
#include "protocol/messages.hpp"

namespace sftc::sil {

struct PlantLinkCounters {
  std::uint32_t commands = 0;          ///< good VALVE_CMD frames applied
  std::uint32_t missing_commands = 0;  ///< periods without this cycle's command
  std::uint32_t rejected = 0;          ///< VALVE_CMD frames failing CRC, length or range
  std::uint32_t status_frames = 0;
  std::uint64_t frames_heard = 0;  ///< every intact VALVE_CMD or ECU_STATUS: the ECU is alive
};

class PlantLink {
 public:
  /// `wait` is called before each drain of the port while no command has arrived; it returns
  /// false when the wait is over (in process: the ECU is driven right there; across processes:
  /// poll with a timeout, returning at once while the port holds frames it has taken, since a
  /// drain ends at the command).
  static constexpr std::uint32_t kDefaultHoldCycles = 3;
  PlantLink(hal::CanPort& port, std::function<bool()> wait,
            std::uint32_t hold_cycles = kDefaultHoldCycles, bool open_bypass_on_timeout = true);

  void operator()(const plant::Outputs& y, std::uint64_t t_us, ControlSample& out);
  const PlantLinkCounters& counters() const { return counters_; }
  std::uint32_t step() const { return step_; }  ///< the period being served (its SYNC's step)

 private:
  void on_frame(const hal::CanFrame& frame, std::uint8_t expected_alive, bool& got_command);

  hal::CanPort& port_;
  std::function<bool()> wait_;
  std::uint32_t hold_cycles_;
  bool open_bypass_on_timeout_;
  std::uint32_t step_ = 0;
  std::uint32_t missed_ = 0;
  Eigen::Vector4d command_ = Eigen::Vector4d::Zero();
  plant::BypassState bypass_{};
  Eigen::Vector4d rho_hat_ = Eigen::Vector4d::Ones();
  PlantLinkCounters counters_{};
};

/// y as the SENSORS frame's signals (float, SI).
protocol::SensorFrame sensor_frame(const plant::Outputs& y);

/// Lockstep SIL in one process over the in-memory bus: plant, ECU app and a recorder on one bus,
/// every signal through the CAN codec. `log` (optional) receives every frame as a candump line.
RunResult run_lockstep_in_process(const RunConfig& config, std::ostream* log);

}  // namespace sftc::sil
