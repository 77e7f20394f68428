// Pressure allocation W, W⁺ (paper eqs. (22)-(23); control/allocation.hpp).
#include <catch2/catch.hpp>

#include "control/allocation.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::fw::Mat3;
using sftc::fw::Mat34;
using sftc::fw::Mat43;
using sftc::fw::Real;
using sftc::fw::Vec3;
using sftc::fw::Vec4;

// W W⁺ = I in float: entries of W are O(1.7), (W Q Wᵀ) has condition number ≈ 30, so the
// product carries a few hundred float ulps at most; 1e-5 is ≈ 100 ulp of 1.
constexpr Real kIdentityTolerance = Real(1e-5);
// A corner whose weight is 1e-4 gets a row of W⁺_Q ∝ its weight: measured 2e-4 of the largest
// entry of W⁺_Q; the bound 1e-3 leaves 5× margin.
constexpr Real kSmallWeight = Real(1e-4);
constexpr Real kNoLoadFraction = Real(1e-3);

}  // namespace

// Property: W has the model.md §4.1 columns fr, fl, rr, rl: row 0 ones, row 1 [a a −b −b]
// (positive pitch moment raises the front), row 2 [−c d −c d] (positive roll raises the left).
TEST_CASE("Allocation matrix rows are heave ones, pitch arms [a a -b -b], roll arms [-c d -c d]",
          "[allocation]") {
  const Real a = Real(kNominalVehicle.cg_to_front_m);
  const Real b = Real(kNominalVehicle.cg_to_rear_m);
  const Real c = Real(kNominalVehicle.cg_to_right_m);
  const Real d = Real(kNominalVehicle.cg_to_left_m);
  Mat34 expected;
  expected << 1, 1, 1, 1,  //
      a, a, -b, -b,        //
      -c, d, -c, d;
  CHECK(sftc::fw::allocation_matrix(kNominalVehicle) == expected);
}

// Property: the paper's W⁺ = Wᵀ(WWᵀ)⁻¹ (Q = I) is a right inverse: W·W⁺ = I.
TEST_CASE("Allocation right inverse with Q = I satisfies W W+ = I", "[allocation]") {
  const Mat34 w = sftc::fw::allocation_matrix(kNominalVehicle);
  const Mat43 w_plus = sftc::fw::weighted_right_inverse(w, Vec4::Ones());
  CHECK((w * w_plus - Mat3::Identity()).cwiseAbs().maxCoeff() <= kIdentityTolerance);
}

// Property: the weighted W⁺_Q = Q Wᵀ(W Q Wᵀ)⁻¹ is a right inverse for any positive Q.
TEST_CASE("Allocation weighted right inverse with Q = diag(1, 0.05, 0.5, 1) satisfies W W+ = I",
          "[allocation]") {
  const Mat34 w = sftc::fw::allocation_matrix(kNominalVehicle);
  const Mat43 w_plus = sftc::fw::weighted_right_inverse(w, Vec4(1, Real(0.05), Real(0.5), 1));
  CHECK((w * w_plus - Mat3::Identity()).cwiseAbs().maxCoeff() <= kIdentityTolerance);
}

// Property: a corner with a tiny weight q receives (almost) no share of any requested force.
TEST_CASE("Allocation puts almost no load on a corner with a tiny weight", "[allocation]") {
  const Mat34 w = sftc::fw::allocation_matrix(kNominalVehicle);
  const Mat43 w_plus = sftc::fw::weighted_right_inverse(w, Vec4(1, kSmallWeight, 1, 1));
  const Real fl_row = w_plus.row(1).cwiseAbs().maxCoeff();
  const Real largest = w_plus.cwiseAbs().maxCoeff();
  CHECK(fl_row <= kNoLoadFraction * largest);
  CHECK((w * w_plus - Mat3::Identity()).cwiseAbs().maxCoeff() <= kIdentityTolerance);
}

// Property: a positive pitch moment request pushes the front struts up and pulls the rear down;
// a positive roll moment pushes the left struts up and pulls the right down.
TEST_CASE("Allocation of pitch and roll moments loads the corners with the model.md signs",
          "[allocation]") {
  const Mat34 w = sftc::fw::allocation_matrix(kNominalVehicle);
  const Mat43 w_plus = sftc::fw::weighted_right_inverse(w, Vec4::Ones());
  const Vec4 pitch_up = w_plus * Vec3(0, 1000, 0);  // fr, fl, rr, rl forces [N]
  const Vec4 roll_left_up = w_plus * Vec3(0, 0, 1000);
  CHECK(pitch_up[0] > 0);
  CHECK(pitch_up[1] > 0);
  CHECK(pitch_up[2] < 0);
  CHECK(pitch_up[3] < 0);
  CHECK(roll_left_up[0] < 0);
  CHECK(roll_left_up[1] > 0);
  CHECK(roll_left_up[2] < 0);
  CHECK(roll_left_up[3] > 0);
}

// Property: a pure heave request with equal weights is shared by all four corners, summing to it.
TEST_CASE("Allocation of a pure heave force sums to the request over the four corners",
          "[allocation]") {
  constexpr Real kHeaveForce_n = Real(4000);
  constexpr Real kForceTolerance_n = Real(0.05);  // float sum of four O(1000 N) shares
  const Mat34 w = sftc::fw::allocation_matrix(kNominalVehicle);
  const Vec4 shares = sftc::fw::weighted_right_inverse(w, Vec4::Ones()) * Vec3(kHeaveForce_n, 0, 0);
  CHECK(shares.sum() == Approx(kHeaveForce_n).margin(kForceTolerance_n));
  CHECK((shares.array() > Real(0)).all());
}
