#pragma once
// Pressure allocation (paper eqs. (22)-(23)): W maps the four actuator forces to the body's
// (heave force, pitch moment, roll moment); P_d = (1/A_p)·W⁺·[u_z, u_θ, u_φ].
#include "control/real.hpp"
#include "vehicle/vehicle_params.hpp"

namespace sftc::fw {

/// W = [1 1 1 1; a a −b −b; −c d −c d] (columns fr, fl, rr, rl).
Mat34 allocation_matrix(const VehicleParams& vehicle);

/// Weighted right inverse W⁺_Q = Q Wᵀ (W Q Wᵀ)⁻¹; Q = I gives the paper's Wᵀ(WWᵀ)⁻¹.
/// With Q = diag(ρ̂) the healthy corners take over the work of weak ones; W·W⁺_Q = I for any Q > 0.
Mat43 weighted_right_inverse(const Mat34& w, const Vec4& q);

/// Pressure references W⁺·demand within ±limit, filled in stages so that saturation costs heave
/// first: pitch and roll (in their demanded direction) up to `tilt_share`·limit, then heave, then
/// the rest of pitch and roll. tilt_share = 1 puts heave last; 0 puts it first.
Vec4 prioritized_allocation(const Mat43& w_plus, const Vec3& demand, Real limit, Real tilt_share);

}  // namespace sftc::fw
