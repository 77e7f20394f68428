// Road heights under the four tyres (model.md §8.1; plant/road.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "plant/road.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::plant::Road;
using sftc::plant::RoadOptions;

constexpr double kPi = 3.14159265358979323846;
// Sums of three sines of O(1e-2) m in double: agreement to 1e-15 m is a few ulp.
constexpr double kHeightTolerance_m = 1e-15;

RoadOptions paper_road() {
  RoadOptions r;
  r.set_kinematics(r.speed_mps, kNominalVehicle.wheelbase_m());
  return r;
}

}  // namespace

// Property: the π form of §8.1 at t = 0.25 s, where sin(2πt) = 1:
// z_fr = 0.01 + 0.005·sin(2.5π) + 0.02·sin(0.05π), z_fl = 0.015 + 0.009·sin(2.75π) +
// 0.02·sin(0.05π).
TEST_CASE("Road front heights follow the pi form of model.md 8.1", "[road]") {
  constexpr double kT_s = 0.25;
  const Road road(paper_road());
  const Eigen::Vector4d h = road.heights(kT_s);
  CHECK(h[0] == Approx(0.01 + 0.005 * std::sin(2.5 * kPi) + 0.02 * std::sin(0.05 * kPi))
                    .margin(kHeightTolerance_m));
  CHECK(h[1] == Approx(0.015 + 0.009 * std::sin(2.75 * kPi) + 0.02 * std::sin(0.05 * kPi))
                    .margin(kHeightTolerance_m));
}

// Property: the literal form (ω-scale 1) uses sin(2t), sin(10t), sin(0.2t), sin(11t).
TEST_CASE("Road literal form uses the sines as printed in the paper", "[road]") {
  constexpr double kT_s = 0.7;
  RoadOptions opts = paper_road();
  opts.omega_scale = 1.0;
  const Road road(opts);
  const Eigen::Vector4d h = road.heights(kT_s);
  CHECK(h[0] == Approx(0.01 * std::sin(2 * kT_s) + 0.005 * std::sin(10 * kT_s) +
                       0.02 * std::sin(0.2 * kT_s))
                    .margin(kHeightTolerance_m));
  CHECK(h[1] == Approx(0.015 * std::sin(2 * kT_s) + 0.009 * std::sin(11 * kT_s) +
                       0.02 * std::sin(0.2 * kT_s))
                    .margin(kHeightTolerance_m));
}

// Property: the rear wheels see exactly the front road delayed by τ_c = (a + b)/v_c.
TEST_CASE("Road rear heights are the front heights delayed by the wheelbase over the speed",
          "[road]") {
  constexpr double kT_s = 1.37;
  const Road road(paper_road());
  const double delay = road.options().rear_delay_s;
  const Eigen::Vector4d now = road.heights(kT_s);
  const Eigen::Vector4d earlier = road.heights(kT_s - delay);
  CHECK(now[2] == earlier[0]);
  CHECK(now[3] == earlier[1]);
  CHECK(delay == Approx(3.1 / 22.0));
}

// Property: the road is zero before t = 0 at the front and before τ_c at the rear.
TEST_CASE("Road is zero before the start and at the rear before the delay", "[road]") {
  const Road road(paper_road());
  const double delay = road.options().rear_delay_s;
  CHECK(road.heights(-0.5) == Eigen::Vector4d::Zero());
  const Eigen::Vector4d early = road.heights(0.5 * delay);
  CHECK(early[0] != 0.0);
  CHECK(early[1] != 0.0);
  CHECK(early[2] == 0.0);
  CHECK(early[3] == 0.0);
}

// Property: a disabled road is flat at every time.
TEST_CASE("Road disabled is flat", "[road]") {
  RoadOptions opts = paper_road();
  opts.enabled = false;
  const Road road(opts);
  CHECK(road.heights(0.25) == Eigen::Vector4d::Zero());
  CHECK(road.heights(3.3) == Eigen::Vector4d::Zero());
}

// Property: heights are a function of the time alone, bit for bit: a road asked for many times
// in a scrambled order, some times again, gives the very bits a fresh road gives for each time, and
// the paper road's shared sines give the bits of the one-track-at-a-time formula of model.md §8.1.
TEST_CASE("Road heights are bit-identical however often and in whatever order they are asked",
          "[road]") {
  RoadOptions with_event = paper_road();
  with_event.events.push_back(sftc::plant::RoadEvent{sftc::plant::RoadEventKind::kBump, 5.0, 0.03,
                                                     1.0, sftc::plant::RoadTracks::kLeft});
  for (const RoadOptions& options : {paper_road(), with_event}) {
    const Road cached(options);
    for (int k = 0; k < 4000; ++k) {
      const double t_s = static_cast<double>((k * 7919) % 3001) * 1e-4 - 0.01;  // some repeat
      const Eigen::Vector4d first = cached.heights(t_s);
      const Eigen::Vector4d again = cached.heights(t_s);
      const Eigen::Vector4d fresh = Road(options).heights(t_s);
      for (int i = 0; i < 4; ++i) {
        CHECK(first[i] == fresh[i]);
        CHECK(again[i] == fresh[i]);
      }
    }
  }
  const Road road(paper_road());
  const double w = kPi;
  for (const double t_s : {0.0, 1e-4, 0.123456, 3.7, 9.9999}) {
    const Eigen::Vector4d h = road.heights(t_s);
    CHECK(h[0] == 0.01 * std::sin(2.0 * w * t_s) + 0.005 * std::sin(10.0 * w * t_s) +
                      0.02 * std::sin(0.2 * w * t_s));
    CHECK(h[1] == 0.015 * std::sin(2.0 * w * t_s) + 0.009 * std::sin(11.0 * w * t_s) +
                      0.02 * std::sin(0.2 * w * t_s));
  }
}
