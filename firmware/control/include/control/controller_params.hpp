#pragma once
// Every gain, limit and switch of the firmware core, in one place, with units.
// Defaults: the 1 kHz float set for τ = 1/30 s (model.md §9b "B2"), see README "Controller tuning".
#include <cstdint>

#include "control/real.hpp"
#include "vehicle/vehicle_params.hpp"

namespace sftc::fw {

enum class ControllerKind : std::uint8_t { kPassive, kSmc, kApidSmc };

/// How the corner loops obtain Ṗ_d and Ṗ (model.md §4.3 and §9b).
enum class DerivativeSource : std::uint8_t {
  kLevant,              ///< second-order sliding-mode differentiator (44)-(45)
  kBackwardDifference,  ///< (x_k − x_{k−1})/T
};

struct ChassisSmcGains {
  Vec3 lambda_per_s{to_real(7.48), to_real(3.01), to_real(10.75)};  ///< Λ for (z, θ, φ)
  Vec3 eta{to_real(3.80), to_real(3.80), to_real(3.80)};  ///< switching gain [m/s², rad/s²]
  Vec3 epsilon{to_real(0.237), to_real(0.237), to_real(0.237)};  ///< boundary layer [m/s, rad/s]
};

struct ApidGains {
  Real kp0_per_s = to_real(13210.0);   ///< initial proportional gain, e in MPa, ū in MPa/s
  Real ki0_per_s2 = to_real(3.466e4);  ///< initial integral gain
  Real kd0 = to_real(13.78);           ///< initial derivative gain (dimensionless)
  Real lambda_per_s = to_real(11.42);  ///< APID sliding surface S = ė + λ e
  Vec3 adapt_rate{to_real(0.945), to_real(6.64e4), to_real(1.9e-4)};  ///< Γ = diag(γp, γI, γd)
  Real gain_floor = to_real(0.5);  ///< projection box lower bound, × initial gain
  /// Projection box upper bound, × initial gain, while every corner is healthy. 1: the law (40)
  /// only ever raises k_p and k_d (their updates are e² and ė²), and on vehicles whose valve and
  /// oil give the loop more gain than the nominal one, raised gains end in a 200 Hz spool limit
  /// cycle (README "Robustness"); k_I still adapts within [floor, 1], its update takes either sign.
  Real gain_ceiling = to_real(1.0);
  /// The upper bound with a dead corner (blended in by 1 − min ρ̂ like the chassis fault gains):
  /// the healthy corners then carry the load a locked strut puts on them.
  Real fault_gain_ceiling = to_real(2.08);
  Real integral_limit_mpa_s = to_real(0.05);  ///< |∫e| bound [MPa·s]
  /// Flow-function floor: f_f = √max(P_s − sgn(ū)P, floor·P_s) (eq. 42 with a floor).
  Real flow_floor = to_real(0.04);
  // --- Issue 11 robustness on unseen vehicles (README "Robustness on unseen vehicles"): a
  // margin-seeking loop gain. The gain a corner loop needs scales with its valve's spool lag τ
  // and flow gain γ√P_s (drawn ±20 %), which y does not reveal; its stability margin does (a
  // spool command ringing at the loop's crossover). ū is multiplied by g, which rises from 1 at
  // `loop_gain_rise_per_s` up to its ceiling (`loop_gain_max`); when the command rings (its
  // first-difference energy over `ringing_filter_s` exceeds `ringing_share` of its energy), the
  // ceiling drops to `ringing_back_off`·g and g with it, at most once per `ringing_refractory_s`.
  // g is blended back to 1 by fault_blend (the fault sets were tuned without it), and never backs
  // off below `loop_gain_min`: a command that keeps ringing at a low g is not the loop's margin
  // (a noisy or failing sensor), and the ECU's guards, not a vanishing loop, handle that.
  // Off by default: it runs each loop at its margin, where the DBC's quantization moves a run's
  // peaks by up to 10 % (README "Robustness on unseen vehicles"); 1.8 with the settings below
  // (tuned on vehicles 1–100 only) is the measured opt-in.
  Real loop_gain_max = to_real(1.0);  ///< 1: off (g ≡ 1)
  Real loop_gain_rise_per_s = to_real(1.0);
  Real ringing_filter_s = to_real(0.1);
  Real ringing_share = to_real(0.9);
  Real ringing_back_off = to_real(0.8);
  Real ringing_refractory_s = to_real(0.2);
  Real loop_gain_min = to_real(0.5);  ///< the projection box's floor of the adaptive gains
};

/// Baseline pressure loop of the "SMC of [18]" comparison: first-order sliding mode on the
/// pressure error with Ṗ_d feed-forward, spool lag not modelled (README "Baseline").
struct PressureSmcGains {
  Real switching_mpa_per_s = to_real(30000.0);  ///< K of ū = Ṗ_d + K·sat(e/Φ)
  Real boundary_mpa = to_real(3.0);             ///< Φ (linear gain K/Φ = 1e4 1/s inside)
  Real flow_floor = to_real(0.04);
};

struct DifferentiatorGains {
  Real lipschitz = to_real(5e4);  ///< L, bound on |d³x/dt³| in MPa/s³
  Real k0 = to_real(2.0);         ///< λ0 = k0·L^{1/3}
  Real k1 = to_real(1.5);         ///< λ1 = k1·L^{1/2}
  Real k2 = to_real(1.1);         ///< α1 = k2·L
};

/// Guards a real ECU needs and the paper does not mention; each is a documented deviation.
struct Guards {
  bool clamp_pressure_ref = true;  ///< |P_d| ≤ pressure_ref_fraction·P_s
  Real pressure_ref_fraction = to_real(0.8);
  /// Within the clamp, fill pitch and roll first (up to tilt_share of the limit), then heave, then
  /// the rest, instead of clipping each corner (which turns a heave demand into tilt).
  bool prioritize_tilt = true;
  Real tilt_share = to_real(1.0);
  bool saturate_spool = true;  ///< |u| ≤ spool_limit_m
  Real spool_limit_m = to_real(0.010);
  bool anti_windup = true;        ///< conditional integration + |∫e| bound
  bool project_gains = true;      ///< adaptive gains kept in a box around their initial values
  bool reject_non_finite = true;  ///< NaN/Inf input → hold spools closed, reset loop states
};

/// Beyond the paper (README "Fault handling"). Tuned on the dead-corner and synchronous-fault
/// scenarios (README "Controller tuning").
/// Where ρ̂ comes from (README "Fault handling").
enum class EffectivenessSource : std::uint8_t {
  kResidual,       ///< the low-passed tracking residual |P_d − P| alone
  kActuatorModel,  ///< the actuator model against the body's response (actuator_model_fdi.hpp)
  kBoth,           ///< the smaller of the two
  /// The control as kBoth; the fault estimate (reported ρ̂, kCornerWeak, the bypass) is the
  /// model's, which the residual may hold but not start: a healthy actuator's losses of tracking
  /// on rough roads still lighten its share of the allocation, and raise no alarm.
  kModelLed,
};

/// ρ̂ below this declares a corner weak (kCornerWeak, and where model-led lets the residual in).
inline constexpr Real kWeakBelow = to_real(0.5);

struct FaultHandling {
  bool estimate_effectiveness = true;  ///< estimate ρ̂ (else ρ̂ ≡ 1)
  /// Model-led (README "Fault handling"): the model finds a dead corner 4–5× sooner and raises
  /// almost no false alarm; the control keeps the smaller of both, as the fault modes, tuned on
  /// the residual, expect (driven by the model alone they miss a dead-corner goal).
  EffectivenessSource source = EffectivenessSource::kModelLed;
  /// Actuator-model FDI: bandwidth of the filter ω²/(s+ω)² on every signal [Hz], memory of the
  /// exponentially weighted least squares [s], weight of the prior ρ = 1 [units of H², 1/s²].
  Real model_filter_hz = to_real(4.0);
  Real model_memory_s = to_real(0.2);
  Real model_prior_weight = to_real(2.0);
  /// The model's least-squares ρ maps to ρ̂ = 1 at or above `model_healthy`, 0 at or below
  /// `model_dead`, linear between: ρ̂ crosses 0.5 at an estimate of 0.3, because ±20 % on the
  /// vehicle scales a healthy corner's estimate by up to about 0.57–1.75 (README "Fault handling").
  Real model_healthy = to_real(0.45);
  Real model_dead = to_real(0.15);
  /// Per-corner consistency: the model may lower a corner's ρ̂ only while that corner's own
  /// tracking residual |P_d − P|, low-passed over `model_gate_filter_s` [s], is at least
  /// `model_gate_mpa` [MPa] (a dead corner cannot track its reference), or while its ρ̂ is already
  /// below 1 and its residual (`residual_filter_s`) above `residual_healthy_mpa` (hysteresis: the
  /// fault modes shrink a weak corner's reference and its residual; a corner back to tracking is
  /// released, since a weak corner gets too little command for the model to see it recover).
  /// 0 disables the gate.
  Real model_gate_mpa = to_real(3.5);
  Real model_gate_filter_s = to_real(0.02);
  /// Model-led's fault estimate (the alarm) also asks the corner's gate residual to be at least
  /// `model_gate_relative` times the lower median of the other corners' not declared weak: a
  /// rough road takes tracking from several healthy corners at once, a fault from its own corner
  /// (README "Fault detection"). The control's weight keeps the gate above. 0 disables.
  Real model_gate_relative = to_real(3.0);
  /// Feasibility weighting of the model's evidence (issue 11, FDI): each period enters the least
  /// squares with the trust e/(e + κ²k), e = |H·1|² the body response the commanded flow makes,
  /// k = |the response the measured pressures and strut motion explain|², whose error is a share
  /// κ of its size on an uncertain vehicle; 0 disables (every period counts fully).
  Real model_motion_weight = to_real(5.0);
  Real residual_filter_s = to_real(0.3);
  Real residual_healthy_mpa = to_real(2.0);  ///< ē at or below this → ρ̂ = 1
  Real residual_dead_mpa = to_real(2.5);     ///< ē at or above this → ρ̂ = 0
  /// ρ̂ falls with the residual filter but recovers at most this fast [1/s] (no mode chatter).
  Real recovery_rate_per_s = to_real(8.0);
  bool reallocate = true;  ///< W⁺_Q = Q Wᵀ(W Q Wᵀ)⁻¹, Q = diag(max(ρ̂, q_min))
  Real q_min = to_real(0.05);
  bool follow_dead_corner = true;  ///< body reference that lets the body follow a dead corner
  /// Unit of body motion per axis (z m, θ rad, φ rad) in the follow reference: a small unit makes
  /// that axis expensive, so heave is kept nearly level and pitch and roll follow the corner.
  Vec3 follow_scale{to_real(0.004812), to_real(0.005881), to_real(0.00533)};
  Real follow_stiffness = to_real(0.956);  ///< κ, weight of "weak corner on the road" vs level body
  Real follow_filter_s = to_real(0.1);     ///< first-order low-pass on the follow reference
  /// Blend the chassis SMC from its nominal gains to `smc_fault` by 1 − min ρ̂: a stiffer body loop
  /// against a locked corner, the smooth one (no 1 kHz roll limit cycle) when healthy.
  bool schedule_smc_gains = true;
  /// The car has a bypass valve per actuator (plant.bypass): a corner whose ρ̂ falls below
  /// `bypass_below` is declared dead, its bypass opened and latched until reset(). It is then a
  /// conventional corner (spring, damper and the bypass damping), not a locked one: its spool is
  /// closed, it gets no share of the demand and its measured force counts as given, and the body
  /// does not follow it (the follow reference is for a rigid corner).
  bool bypass_dead_corner = false;
  Real bypass_below = to_real(0.5);
  /// Issue 11 robustness (README "Robustness on unseen vehicles"): while some bypass is already
  /// open, a further corner is declared dead only after its ρ̂ has stayed below `bypass_below` this
  /// long [s]. Opening a bypass steps the car from a locked to a conventional corner; while the
  /// body settles, the healthy corners lose tracking (their residual rises for up to ≈ 0.4 s,
  /// measured on tuning vehicles 1–100), which the residual cannot tell from a fault, and a latched
  /// bypass on a healthy corner leaves two actuators for three body axes. The first bypass is not
  /// delayed.
  Real bypass_confirm_s = to_real(0.5);
};

/// Ride law for real roads (README "Ride control"), in place of the chassis SMC when enabled: the
/// built-in road scenarios turn it on for apid-smc, the paper's scenarios keep the paper's law.
struct RideGains {
  bool enabled = false;
  /// Skyhook per axis (z, θ, φ) as a rate of the axis' own inertia: u_j = −I_j·k_j·ẋ_j,hp [1/s].
  Vec3 skyhook_per_s{to_real(6.0), to_real(6.0), to_real(6.0)};
  /// The body rates are high-passed with this time constant [s]: below 1/(2π·it) the body follows
  /// the road on its springs instead of being held in space (the travel of the conventional car).
  Real body_follow_s = to_real(0.5);
  /// Groundhook per corner on the estimated wheel velocity, F = c_g·ż_u,hp [N·s/m].
  Real groundhook_ns_per_m = to_real(0.0);
  /// The wheel velocity is high-passed with this time constant [s] (the road-following part of
  /// the wheel's motion is not damped, only its hop).
  Real wheel_follow_s = to_real(0.05);
  /// Cancels this much of the passive damper on the estimated strut velocity,
  /// F = +c_x·(ż_s − ż_u) [N·s/m]: the damper's force carries the wheel's motion into the body.
  Real damper_cancel_ns_per_m = to_real(200.0);
  /// Share of the estimated load flow αA_p·v̂ + βP fed forward into the pressure loop (0 … 1): it
  /// makes the actuator transparent to the strut's motion, which the PID alone only rejects.
  Real load_flow_feedforward = to_real(0.0);
  // --- Lift-off guard (issue 11 item 1, README "Ride control" step 6): the tyre load estimated
  // from the wheel's force balance, F_t = F_static + m_u·z̈_u − (k_s·Δ + c_s·v̂) + A_p·P, with v̂
  // the strut-velocity estimate above, Δ its leaky integral and z̈_u the difference of ż_u.
  /// Low-pass time constant of the tyre-load estimate [s] (it differences ż_u, itself from Ṗ).
  Real tyre_load_filter_s = to_real(0.0005);
  /// The strut deflection Δ is v̂ integrated with this leak time constant [s] (no drift).
  Real deflection_follow_s = to_real(1.0);
  /// The guard acts on a corner whose estimated tyre load is below this share of its static
  /// load (0 … 1): it pushes the wheel down (actuator force up on the body) by
  /// `lift_guard_gain`·(share·F_static − F̂_t) and drops that corner's damper cancel.
  Real lift_guard_below = to_real(0.7);
  /// Force per newton of tyre-load deficit below the guard's threshold [N/N]; 0 = guard off,
  /// the default: F̂_t sees the spool commands through v̂ (the pressure equation), so the guard
  /// closes a loop through the actuator model that an open-loop replay drives unstable (the
  /// MCU golden run left the SSE host's commands by 12.8 mm at 0.5 N/N; README step 6).
  Real lift_guard_gain = to_real(0.0);
  /// While a corner is guarded its share of the skyhook's body force (W⁺·u) is taken back too.
  bool lift_guard_drops_skyhook = true;
  /// The damper cancel and the skyhook share are handed over across this band of the deficit, a
  /// share of the static load (0 at the threshold, whole at `lift_guard_below` − band): a law
  /// without a step, so a rounding difference cannot switch it (the SSE and scalar builds).
  Real lift_guard_band = to_real(0.1);
};

struct ControllerParams {
  ControllerKind kind = ControllerKind::kApidSmc;
  Real period_s =
      to_real(1e-3);  ///< control period T (1 kHz default; 1e-4 for the paper's setting)
  VehicleParams vehicle = kNominalVehicle;  ///< the controller's (nominal) model
  ChassisSmcGains smc{};
  /// First-order low-pass time constant on the chassis SMC's time-delay estimate of the passive
  /// body accelerations [s]; it differentiates the measured rates, so it carries their noise / T.
  Real passive_filter_s = to_real(0.0);
  /// > 0: estimate the passive accelerations with a second-order disturbance observer of this
  /// bandwidth [Hz] on the measured rates instead (no differentiation of the noisy rates).
  Real passive_observer_hz = to_real(0.0);
  /// The chassis SMC gains with a weak corner (blended in by faults.schedule_smc_gains).
  ChassisSmcGains smc_fault{{to_real(8.215), to_real(3.01), to_real(16.9)},
                            {to_real(3.6), to_real(5.114), to_real(4.408)},
                            {to_real(0.245), to_real(0.237), to_real(0.237)}};
  ApidGains apid{};
  PressureSmcGains pressure_smc{};
  DifferentiatorGains differentiator{};
  DerivativeSource derivative_source = DerivativeSource::kBackwardDifference;
  Guards guards{};
  FaultHandling faults{};
  RideGains ride{};
};

}  // namespace sftc::fw
