#include "control/actuator_model_fdi.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "control/allocation.hpp"

namespace sftc::fw {

ActuatorModelFdi::ActuatorModelFdi(const FaultHandling& cfg, const VehicleParams& vehicle,
                                   Real period_s)
    : cfg_(cfg), period_s_(period_s) {
  // The exponentials are taken once here, never per step.
  spool_blend_ = to_real(1.0 - std::exp(-static_cast<double>(period_s) / vehicle.spool_tau_s));
  omega_per_s_ = to_real(2.0 * 3.14159265358979323846 * static_cast<double>(cfg.model_filter_hz));
  forget_ = to_real(std::exp(-static_cast<double>(period_s / cfg.model_memory_s)));
  const double stiffness = vehicle.alpha_n_per_m5 * vehicle.piston_area_m2;
  flow_gain_ = to_real(vehicle.gamma_flow / stiffness);
  strut_stiffness_inv_ = to_real(1.0 / stiffness);
  supply_pa_ = to_real(vehicle.supply_pressure_pa);
  beta_per_s_ = to_real(vehicle.beta_per_s);
  area_m2_ = to_real(vehicle.piston_area_m2);
  for (std::size_t i = 0; i < kCorners; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    spring_n_per_m_[c] = to_real(vehicle.spring_n_per_m[i]);
    damper_ns_per_m_[c] = to_real(vehicle.damper_ns_per_m[i]);
  }
  inertia_ = Vec3(to_real(vehicle.body_mass_kg), to_real(vehicle.pitch_inertia_kgm2),
                  to_real(vehicle.roll_inertia_kgm2));
  w_ = allocation_matrix(vehicle);
  prior_weight_ = cfg.model_prior_weight;
  motion_weight_ = cfg.model_motion_weight;
}

void ActuatorModelFdi::reset() {
  spool_m_.setZero();
  v_cmd_mps_.setZero();
  pressure_ = {};
  v_cmd_ = {};
  rate_ = {};
  info_.setZero();
  moment_.setZero();
  rho_.setOnes();
}

template <int N>
Eigen::Matrix<Real, N, 1> ActuatorModelFdi::advance(Svf<N>& s,
                                                    const Eigen::Matrix<Real, N, 1>& x) const {
  // Semi-implicit Euler of ẋ1 = x2, ẋ2 = ω²(x − x1) − 2ω x2; returns s²F[x] = ẋ2. The same
  // discretisation on every channel keeps the filtered equation consistent (ωT ≪ 1).
  const Real w = omega_per_s_;
  Eigen::Matrix<Real, N, 1> ddf = w * w * (x - s.f) - (Real(2) * w) * s.sf;
  s.sf += period_s_ * ddf;
  s.f += period_s_ * s.sf;
  return ddf;
}

const Vec4& ActuatorModelFdi::update(const FdiInputs& in) {
  // The spool the last command moved over the past period (zero-order hold through the lag).
  spool_m_ += spool_blend_ * (in.last_spool_cmd_m - spool_m_);
  for (Eigen::Index c = 0; c < 4; ++c) {
    const Real xv = spool_m_[c];
    const Real drop =
        xv >= Real(0) ? supply_pa_ - in.pressure_pa[c] : supply_pa_ + in.pressure_pa[c];
    v_cmd_mps_[c] = flow_gain_ * std::sqrt(std::max(drop, Real(0))) * xv;
  }
  const Vec4 ddp = advance(pressure_, in.pressure_pa);
  advance(v_cmd_, v_cmd_mps_);
  const Vec3 ddr = advance(rate_, in.rate);
  // F[v_p] and sF[v_p] from the pressure's filter states: v_p = −(Ṗ + βP)/(αA_p).
  const Vec4 fvp = -strut_stiffness_inv_ * (pressure_.sf + beta_per_s_ * pressure_.f);
  const Vec4 sfvp = -strut_stiffness_inv_ * (ddp + beta_per_s_ * pressure_.sf);
  const Vec4 known_force_rate = area_m2_ * pressure_.sf - spring_n_per_m_.cwiseProduct(fvp) -
                                damper_ns_per_m_.cwiseProduct(sfvp);
  const Vec3 known = (w_ * known_force_rate).cwiseQuotient(inertia_);
  const Vec3 z = ddr - known;
  const Vec4 psi =
      spring_n_per_m_.cwiseProduct(v_cmd_.f) + damper_ns_per_m_.cwiseProduct(v_cmd_.sf);
  Mat34 h = -w_ * psi.asDiagonal();
  for (Eigen::Index r = 0; r < 3; ++r) h.row(r) /= inertia_[r];
  // Exponentially weighted means (not sums), so the prior weight is in the units of H².
  Real keep = forget_;
  Real take = Real(1) - forget_;
  if (motion_weight_ > Real(0)) {
    // Trust in this period's equation: the commanded flow's effect on the body against what the
    // measured pressures and strut motion explain, whose error is a share of its size (±20 % on
    // the vehicle). A period in which the road drives the struts far harder than the spools do
    // holds the estimate instead of moving it.
    const Real evidence = (h * Vec4::Ones()).squaredNorm();
    const Real doubt = motion_weight_ * motion_weight_ * known.squaredNorm();
    take *= evidence / (evidence + doubt + std::numeric_limits<Real>::min());
    keep = Real(1) - take;
  }
  info_ = keep * info_ + take * (h.transpose() * h);
  moment_ = keep * moment_ + take * (h.transpose() * z);
  Eigen::Matrix<Real, 4, 4> a = info_;
  a.diagonal().array() += prior_weight_;
  rho_ = a.ldlt().solve(moment_ + Vec4::Constant(prior_weight_));
  return rho_;
}

}  // namespace sftc::fw
