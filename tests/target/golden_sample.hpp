#pragma once
// The controller input of one golden record, and the parameters a golden file was recorded with.
#include "control/controller.hpp"
#include "control/gain_sets.hpp"
#include "golden_format.hpp"

namespace sftc::golden {

/// The parameters the target images build (control/gain_sets.hpp, τ = 1/30 s APID-SMC), with the
/// ride law switched on for a kRideLaw file (what the experiment does on a road scenario).
inline fw::ControllerParams params_for_law(std::uint32_t law) {
  fw::ControllerParams p =
      fw::default_params_for_spool(fw::ControllerKind::kApidSmc, kDefaultSpoolTau_s);
  p.ride.enabled = law == kRideLaw;
  return p;
}

inline fw::SensorSample sample_of(const Record& r) {
  fw::SensorSample s;
  s.pressure_pa = fw::Vec4(r.y[0], r.y[1], r.y[2], r.y[3]);
  s.pose = fw::Vec3(r.y[4], r.y[5], r.y[6]);
  s.rate = fw::Vec3(r.y[7], r.y[8], r.y[9]);
  return s;
}

/// Stores the controller's outputs of one step into the record (what the targets compare).
inline void store_outputs(const fw::ControlOutput& o, Record& r) {
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<std::size_t>(i);
    r.spool_cmd_m[c] = o.spool_cmd_m[i];
    r.pressure_ref_pa[c] = o.pressure_ref_pa[i];
    r.rho_hat[c] = o.effectiveness[i];
  }
  r.flags = o.flags;
}

}  // namespace sftc::golden
