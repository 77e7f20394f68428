#pragma once
// Scalar type of the firmware core: float by default (a Cortex-M4F has a single-precision FPU).
#include <Eigen/Core>

namespace sftc::fw {

#ifdef SFTC_FIRMWARE_DOUBLE
using Real = double;
#else
using Real = float;
#endif

using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Vec4 = Eigen::Matrix<Real, 4, 1>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Mat34 = Eigen::Matrix<Real, 3, 4>;
using Mat43 = Eigen::Matrix<Real, 4, 3>;

constexpr Real to_real(double v) {
  return static_cast<Real>(v);
}
/// Pressures are handled in MPa inside the controller for numerical hygiene (model.md §9.4).
inline constexpr Real kPaPerMPa = to_real(1e6);

}  // namespace sftc::fw
