#pragma once
// Which corners are declared dead and their bypass valves opened (faults.bypass_dead_corner,
// README "The bypass valves"): a corner whose ρ̂ falls below `bypass_below` is latched open. While
// some bypass is already open, a further corner must stay below for `bypass_confirm_s` first:
// opening a bypass steps the car from a locked to a conventional corner, and while the body
// settles the healthy corners' tracking residuals rise (README "Robustness on unseen vehicles").
#include <algorithm>
#include <array>

#include "control/controller_params.hpp"
#include "control/real.hpp"

namespace sftc::fw {

class BypassLatch {
 public:
  using State = std::array<bool, kCorners>;

  /// One control period: ρ̂ of this period, the period dt_s [s]. Returns the latched state.
  const State& update(const Vec4& rho_hat, const FaultHandling& cfg, Real dt_s) {
    // The latches before this period's: corners falling in the same period are each a first one.
    const bool some_open = std::any_of(open_.begin(), open_.end(), [](bool b) { return b; });
    for (std::size_t i = 0; i < kCorners; ++i) {
      const bool weak = rho_hat[static_cast<Eigen::Index>(i)] < cfg.bypass_below;
      weak_for_s_[i] = weak ? weak_for_s_[i] + dt_s : Real(0);
      const bool dead = weak && (!some_open || weak_for_s_[i] >= cfg.bypass_confirm_s);
      open_[i] = open_[i] || dead;
    }
    return open_;
  }
  const State& open() const { return open_; }

 private:
  State open_{};
  std::array<Real, kCorners> weak_for_s_{};  ///< how long each ρ̂ has stayed below bypass_below
};

}  // namespace sftc::fw
