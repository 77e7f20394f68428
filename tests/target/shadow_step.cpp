#include "shadow_step.hpp"

#include <algorithm>

#include "control/allocation.hpp"

namespace sftc::target {
namespace {
using fw::Mat43;
using fw::Real;
using fw::Vec3;
using fw::Vec4;
}  // namespace

ShadowStep::ShadowStep(const fw::ControllerParams& p)
    : p_(p),
      w_(fw::allocation_matrix(p.vehicle)),
      w_plus_all_healthy_(fw::weighted_right_inverse(w_, Vec4::Ones()) /
                          fw::to_real(p.vehicle.piston_area_m2)),
      smc_(p.smc, p.smc_fault, p.vehicle),
      effectiveness_(p.faults),
      dead_corner_ref_(p.faults, p.vehicle) {
  const fw::ValveModel valve{fw::to_real(p.vehicle.supply_pressure_pa) / fw::kPaPerMPa,
                             fw::to_real(p.vehicle.gamma_flow),
                             p.guards.saturate_spool ? p.guards.spool_limit_m : Real(0)};
  for (std::size_t i = 0; i < kCorners; ++i) {
    apid_[i] = fw::AdaptivePid(p.apid, p.guards, valve);
    ref_rate_[i] = fw::RateEstimator(p.derivative_source, p.differentiator);
    meas_rate_[i] = fw::RateEstimator(p.derivative_source, p.differentiator);
  }
}

Vec4 ShadowStep::allocate(const Vec3& forces, const Vec4& pressure_pa) const {
  const Real area = fw::to_real(p_.vehicle.piston_area_m2);
  Vec4 q = Vec4::Ones();
  Vec3 demand = forces;
  if (p_.faults.reallocate) {
    const Vec4 weakness = Vec4::Ones() - rho_;
    demand -= w_ * (area * weakness.cwiseProduct(pressure_pa));
    q = rho_.cwiseMax(p_.faults.q_min);
  }
  const Mat43 w_plus = (q.array() == Real(1)).all()
                           ? w_plus_all_healthy_
                           : Mat43(fw::weighted_right_inverse(w_, q) / area);
  if (!p_.guards.clamp_pressure_ref) return w_plus * demand;
  const Real limit = p_.guards.pressure_ref_fraction * fw::to_real(p_.vehicle.supply_pressure_pa);
  if (!p_.guards.prioritize_tilt) return (w_plus * demand).cwiseMax(-limit).cwiseMin(limit);
  return fw::prioritized_allocation(w_plus, demand, limit, p_.guards.tilt_share)
      .cwiseMax(-limit)
      .cwiseMin(limit);
}

}  // namespace sftc::target
