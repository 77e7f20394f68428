#pragma once
// The tuned gain sets (README "Controller tuning"). ControllerParams{} holds the τ = 1/30 s set;
// the fast-spool set below is for τ = 3 ms at the same 1 kHz rate.
#include "control/controller_params.hpp"

namespace sftc::fw {

/// Spool time constants at or below this [s] use the fast-spool set.
inline constexpr double kFastSpoolTauMax_s = 0.01;

/// τ = 3 ms at 1 kHz: fixed PID (adaptation only ratchets k_p and k_d up to their ceiling here and
/// always hurt), a stiffer body loop, no ρ̂ (its residual thresholds are tuned for τ = 1/30 s and
/// flag healthy corners on uncertain vehicles at this rate). Meets the nominal goal at 1 kHz but is
/// not robust to ±20 % parameters there; at 2 kHz a separate set is
/// (sil/scenarios/fast-spool-2khz.toml).
inline ControllerParams fast_spool_params(ControllerParams p) {
  p.apid.kp0_per_s = to_real(2896.0);
  p.apid.ki0_per_s2 = to_real(4.911e4);
  p.apid.kd0 = to_real(1.269);
  p.apid.adapt_rate = Vec3::Zero();
  p.smc.lambda_per_s = Vec3(to_real(10.3), to_real(3.249), to_real(23.68));
  p.smc.eta = Vec3(to_real(5.771), to_real(5.002), to_real(6.369));
  p.smc.epsilon = Vec3(to_real(0.3138), to_real(0.2129), to_real(0.07614));
  p.faults.estimate_effectiveness = false;
  // Ride law (README "Ride control"): the fast spool can carry a groundhook and the load-flow
  // feed-forward, which at τ = 1/30 s arrive too late to help. The groundhook over a wider band
  // (0.1 s) with most of the passive damper cancelled is the measured frontier's point at the
  // old DTL (issue 11 item 1, road seeds 1-2: Wk 0.79 at DTL 1.03; the old set 0.84 at 1.02).
  p.ride.skyhook_per_s = Vec3::Constant(to_real(10.0));
  p.ride.groundhook_ns_per_m = to_real(1000.0);
  p.ride.wheel_follow_s = to_real(0.1);
  p.ride.damper_cancel_ns_per_m = to_real(900.0);
  p.ride.load_flow_feedforward = to_real(1.0);
  return p;
}

/// The defaults for a spool time constant: the τ = 1/30 s set, or the fast-spool set.
inline ControllerParams default_params_for_spool(ControllerKind kind, double spool_tau_s) {
  ControllerParams p;
  p.kind = kind;
  p.vehicle.spool_tau_s = spool_tau_s;
  return spool_tau_s <= kFastSpoolTauMax_s ? fast_spool_params(p) : p;
}

}  // namespace sftc::fw
