#include "firmware/allocation.hpp"

#include <Eigen/LU>

namespace sftc::fw {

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

}  // namespace sftc::fw
