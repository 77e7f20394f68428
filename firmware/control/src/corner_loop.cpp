#include "control/corner_loop.hpp"

#include <algorithm>
#include <cmath>

namespace sftc::fw {

SpoolCommand invert_valve(Real rate_mpa_per_s, Real pressure_mpa, Real flow_floor,
                          const ValveModel& valve) {
  const Real direction = rate_mpa_per_s >= Real(0) ? Real(1) : Real(-1);
  const Real drop_mpa =
      std::max(valve.supply_mpa - direction * pressure_mpa, flow_floor * valve.supply_mpa);
  const Real flow = std::sqrt(drop_mpa * kPaPerMPa);
  SpoolCommand cmd;
  cmd.spool_m = rate_mpa_per_s * kPaPerMPa / (valve.gamma_si * flow);
  if (valve.spool_limit_m > Real(0) && std::abs(cmd.spool_m) > valve.spool_limit_m) {
    cmd.spool_m = std::copysign(valve.spool_limit_m, cmd.spool_m);
    cmd.saturated = true;
  }
  return cmd;
}

}  // namespace sftc::fw
