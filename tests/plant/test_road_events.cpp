// Discrete road events (plant/road_events.hpp) through the road model at speed.
#include <catch2/catch.hpp>

#include "plant/road.hpp"

namespace {

using sftc::plant::Road;
using sftc::plant::RoadEvent;
using sftc::plant::RoadEventKind;
using sftc::plant::RoadOptions;
using sftc::plant::RoadTracks;
using sftc::plant::RoadType;

constexpr double kSpeed_mps = 10.0;
constexpr double kStart_m = 20.0, kHeight_m = 0.05, kLength_m = 0.8;
constexpr double kExact = 1e-15;  // a few ulp of 5 cm

Road event_road(RoadEventKind kind, RoadTracks tracks = RoadTracks::kBoth) {
  RoadOptions r;
  r.type = RoadType::kFlat;
  r.set_kinematics(kSpeed_mps, 3.1);
  r.events.push_back(RoadEvent{kind, kStart_m, kHeight_m, kLength_m, tracks});
  return Road(r);
}

/// Time at which the front axle is s metres into the event.
double at(double s_m) {
  return (kStart_m + s_m) / kSpeed_mps;
}

}  // namespace

// Property: a cosine bump peaks at h in its middle, both front wheels, and is zero outside.
TEST_CASE("Road bump is a cosine of its height and length on both tracks", "[road][events]") {
  const Road road = event_road(RoadEventKind::kBump);
  CHECK(road.heights(at(0.5 * kLength_m))[0] == Approx(kHeight_m).margin(kExact));
  CHECK(road.heights(at(0.5 * kLength_m))[1] == Approx(kHeight_m).margin(kExact));
  CHECK(road.heights(at(0.25 * kLength_m))[0] == Approx(0.5 * kHeight_m).margin(kExact));
  CHECK(road.heights(at(-0.01))[0] == 0.0);
  CHECK(road.heights(at(kLength_m + 0.01))[0] == 0.0);
}

// Property: a pothole is the bump downwards.
TEST_CASE("Road pothole is the negative bump", "[road][events]") {
  const Road road = event_road(RoadEventKind::kPothole);
  CHECK(road.heights(at(0.5 * kLength_m))[0] == Approx(-kHeight_m).margin(kExact));
}

// Property: a one-track event (left) moves fl and rl only.
TEST_CASE("Road bump on the left track leaves the right wheels flat", "[road][events]") {
  const Road road = event_road(RoadEventKind::kBump, RoadTracks::kLeft);
  const Eigen::Vector4d front = road.heights(at(0.5 * kLength_m));
  CHECK(front[0] == 0.0);
  CHECK(front[1] == Approx(kHeight_m).margin(kExact));
  const Eigen::Vector4d rear = road.heights(at(0.5 * kLength_m) + 3.1 / kSpeed_mps);
  CHECK(rear[2] == 0.0);
  CHECK(rear[3] == Approx(kHeight_m).margin(kExact));
}

// Property: a step ramps smoothly (half way at L/2) and stays at h after its length.
TEST_CASE("Road step rises smoothly and stays up", "[road][events]") {
  const Road road = event_road(RoadEventKind::kStep);
  CHECK(road.heights(at(0.5 * kLength_m))[0] == Approx(0.5 * kHeight_m).margin(kExact));
  CHECK(road.heights(at(kLength_m + 50.0))[0] == kHeight_m);
}

// Property: a speed bump has a plateau at h over its middle half and ramps of L/4.
TEST_CASE("Road speed bump has a flat top between its ramps", "[road][events]") {
  const Road road = event_road(RoadEventKind::kSpeedBump);
  CHECK(road.heights(at(0.3 * kLength_m))[0] == kHeight_m);
  CHECK(road.heights(at(0.7 * kLength_m))[0] == kHeight_m);
  CHECK(road.heights(at(0.125 * kLength_m))[0] == Approx(0.5 * kHeight_m).margin(kExact));
  CHECK(road.heights(at(0.875 * kLength_m))[0] == Approx(0.5 * kHeight_m).margin(kExact));
}

// Property: events out of range are refused when the road is built.
TEST_CASE("Road refuses an event without height or length", "[road][events]") {
  RoadOptions r;
  r.type = RoadType::kFlat;
  r.events.push_back(RoadEvent{RoadEventKind::kBump, 1.0, 0.0, 1.0, RoadTracks::kBoth});
  CHECK_THROWS_AS(Road(r), std::invalid_argument);
  r.events[0] = RoadEvent{RoadEventKind::kBump, 1.0, 0.05, -1.0, RoadTracks::kBoth};
  CHECK_THROWS_AS(Road(r), std::invalid_argument);
}
