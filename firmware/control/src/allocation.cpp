#include "control/allocation.hpp"

#include <Eigen/LU>
#include <algorithm>

namespace sftc::fw {
namespace {

/// Largest s ∈ [0, 1] with |base + s·extra| ≤ limit on every corner (base already within it).
Real feasible_fraction(const Vec4& base, const Vec4& extra, Real limit) {
  Real s = Real(1);
  for (Eigen::Index i = 0; i < 4; ++i) {
    if (extra[i] > Real(0)) s = std::min(s, (limit - base[i]) / extra[i]);
    if (extra[i] < Real(0)) s = std::min(s, (-limit - base[i]) / extra[i]);
  }
  return std::max(s, Real(0));
}

}  // namespace

Mat34 allocation_matrix(const VehicleParams& vehicle) {
  Mat34 w;
  for (std::size_t i = 0; i < kCorners; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    w(0, c) = Real(1);
    w(1, c) = to_real(vehicle.lever_x_m(i));
    w(2, c) = to_real(vehicle.lever_y_m(i));
  }
  return w;
}

Mat43 weighted_right_inverse(const Mat34& w, const Vec4& q) {
  const Mat43 qwt = q.asDiagonal() * w.transpose();
  const Mat3 wqwt = w * qwt;
  return qwt * wqwt.inverse();
}

Vec4 prioritized_allocation(const Mat43& w_plus, const Vec3& demand, Real limit, Real tilt_share) {
  const Vec4 tilt = w_plus * Vec3(Real(0), demand[1], demand[2]);
  const Vec4 heave = w_plus * Vec3(demand[0], Real(0), Real(0));
  const Real first = feasible_fraction(Vec4::Zero(), tilt, tilt_share * limit);
  Vec4 p = first * tilt;
  p += feasible_fraction(p, heave, limit) * heave;
  return p + feasible_fraction(p, (Real(1) - first) * tilt, limit) * (Real(1) - first) * tilt;
}

}  // namespace sftc::fw
