#include "control/pressure_smc.hpp"

#include <algorithm>

namespace sftc::fw {

SpoolCommand PressureSmc::step(const CornerSignals& in) const {
  const Real e = in.ref_mpa - in.meas_mpa;
  const Real sat = std::clamp(e / gains_.boundary_mpa, Real(-1), Real(1));
  const Real u_bar = in.ref_rate_mpa_per_s + gains_.switching_mpa_per_s * sat;
  return invert_valve(u_bar, in.meas_mpa, gains_.flow_floor, valve_);
}

}  // namespace sftc::fw
