#pragma once
// ρ̂ per actuator from a model of the actuator and the body's response to it (issue 11, FDI).
//
// The pressure equation (model.md §3) of corner i, ż_s − ż_u = v_i the strut velocity,
//   Ṗ_i = −β P_i − α A_p v_i + ρ_i γ f_f(P_i, x_v,i) x_v,i,
// gives v_i = ρ_i v_cmd,i + v_p,i once the spool x_v is taken through its known lag τ from the
// commands: v_cmd = γ f_f x̂_v/(α A_p) is the strut motion the commanded flow makes, and
// v_p = −(Ṗ + β P)/(α A_p) the (small) part the measured pressure takes up. The strut velocity
// cannot be estimated corner by corner from y (the road is the unknown input that moves the wheel),
// but the body measures what the struts do: with Fsd_i = k_s δ_i + c_s v_i the spring-damper force,
//   diag(M, I_yy, I_xx)·ṙ = W (A_p P − Fsd),   r = (ż, θ̇, φ̇) measured.
// Multiplied by s (so the strut deflection is not needed) and passed through the same filter
// F(s) = ω²/(s + ω)² on every signal (so no signal is differentiated), it is linear in ρ:
//   z = M_b s²F[r] − W A_p sF[P] + W (k_s F[v_p] + c_s sF[v_p]) = −W diag(k_s F[v_cmd] + c_s
//   sF[v_cmd]) ρ.
// Three equations per period for four unknowns: ρ follows by exponentially weighted least squares
// over the last `model_memory_s`, regularised towards ρ = 1 (no excitation, no evidence of a
// fault). Nominal parameters only; no wheel or tyre model is needed, so the road never enters.
#include "control/controller_params.hpp"
#include "control/real.hpp"
#include "vehicle/vehicle_params.hpp"

namespace sftc::fw {

/// What the ECU knows in one period: the measured outputs and the command it sent last period.
struct FdiInputs {
  Vec4 pressure_pa = Vec4::Zero();
  Vec3 rate = Vec3::Zero();              ///< ż [m/s], θ̇ [rad/s], φ̇ [rad/s]
  Vec4 last_spool_cmd_m = Vec4::Zero();  ///< the spool commands applied over the past period
};

class ActuatorModelFdi {
 public:
  ActuatorModelFdi() = default;
  ActuatorModelFdi(const FaultHandling& cfg, const VehicleParams& vehicle, Real period_s);

  void reset();
  /// One period; returns the unclamped least-squares ρ per corner (1 with no excitation).
  const Vec4& update(const FdiInputs& in);
  const Vec4& rho() const { return rho_; }
  /// The commanded strut velocity v_cmd per corner [m/s] (for tests and logs).
  const Vec4& commanded_strut_velocity_mps() const { return v_cmd_mps_; }

 private:
  /// Two states of F(s) = ω²/(s+ω)² per channel: F[x] and sF[x]; s²F[x] = ω²(x − F[x]) − 2ω sF[x].
  template <int N>
  struct Svf {
    Eigen::Matrix<Real, N, 1> f = Eigen::Matrix<Real, N, 1>::Zero();
    Eigen::Matrix<Real, N, 1> sf = Eigen::Matrix<Real, N, 1>::Zero();
  };
  template <int N>
  Eigen::Matrix<Real, N, 1> advance(Svf<N>& s, const Eigen::Matrix<Real, N, 1>& x) const;

  FaultHandling cfg_{};
  Real period_s_ = to_real(1e-3);
  Real spool_blend_ = Real(0);  ///< 1 − exp(−T/τ): the lag over one period of held command
  Real omega_per_s_ = Real(1);  ///< ω of F
  Real forget_ = Real(0);       ///< λ = exp(−T/memory)
  Real flow_gain_ = Real(0);    ///< γ/(α A_p) [m/s per m·√Pa]
  Real supply_pa_ = Real(0);
  Real beta_per_s_ = Real(0);
  Real strut_stiffness_inv_ = Real(0);  ///< 1/(α A_p) [m/Pa]
  Real area_m2_ = Real(0);
  Vec4 spring_n_per_m_ = Vec4::Zero();
  Vec4 damper_ns_per_m_ = Vec4::Zero();
  Mat34 w_ = Mat34::Zero();  ///< rows heave, pitch, roll over (M, I_yy, I_xx)
  Vec3 inertia_ = Vec3::Ones();
  Real prior_weight_ = Real(0);
  Real motion_weight_ =
      Real(0);  ///< κ of the per-period trust (FaultHandling::model_motion_weight)

  Vec4 spool_m_ = Vec4::Zero();  ///< x̂_v
  Vec4 v_cmd_mps_ = Vec4::Zero();
  Svf<4> pressure_{};
  Svf<4> v_cmd_{};
  Svf<3> rate_{};
  Eigen::Matrix<Real, 4, 4> info_ = Eigen::Matrix<Real, 4, 4>::Zero();  ///< Σ λ^k HᵀH
  Vec4 moment_ = Vec4::Zero();                                          ///< Σ λ^k Hᵀz
  Vec4 rho_ = Vec4::Ones();
};

}  // namespace sftc::fw
