#include "control/dead_corner_reference.hpp"

#include <Eigen/LU>
#include <algorithm>

#include "control/allocation.hpp"

namespace sftc::fw {

DeadCornerReference::DeadCornerReference(const FaultHandling& cfg, const VehicleParams& vehicle)
    : cfg_(cfg),
      w_(allocation_matrix(vehicle)),
      road_per_pa_(to_real(1.0 / (vehicle.alpha_n_per_m5 * vehicle.piston_area_m2) +
                           vehicle.piston_area_m2 / vehicle.tyre_n_per_m[0])) {}

void DeadCornerReference::reset() {
  filtered_.setZero();
  started_ = false;
}

BodyReference DeadCornerReference::update(const Vec3& pose, const Vec4& pressure_pa,
                                          const Vec4& rho_hat, Real dt_s) {
  const Vec3 sigma = cfg_.follow_scale;  // per-axis scale: a unit of body motion on each axis
  Mat3 normal = Mat3::Identity();
  Vec3 rhs = Vec3::Zero();
  for (Eigen::Index i = 0; i < 4; ++i) {
    const Real weakness = Real(1) - rho_hat[i];
    if (weakness <= Real(0)) continue;
    const Vec3 w_scaled = w_.col(i).cwiseProduct(sigma);  // corner height per unit scaled motion
    const Real corner_height = w_.col(i).dot(pose);
    const Real road_estimate = corner_height + road_per_pa_ * pressure_pa[i];
    const Real k = cfg_.follow_stiffness * weakness / w_scaled.squaredNorm();
    normal += k * w_scaled * w_scaled.transpose();
    rhs += k * w_scaled * road_estimate;
  }
  const Vec3 target = sigma.cwiseProduct(normal.inverse() * rhs);
  // First-order filter: smooths the pressure-borne part of ẑ_r and gives ẋ_d without differencing.
  if (!started_) filtered_ = target;
  started_ = true;
  const Real blend = std::min(Real(1), dt_s / cfg_.follow_filter_s);
  BodyReference ref;
  ref.rate = (target - filtered_) / cfg_.follow_filter_s;
  filtered_ += blend * (target - filtered_);
  ref.pose = filtered_;
  return ref;
}

}  // namespace sftc::fw
