// The road sampled once and shared between plants (plant/road_samples.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "plant/plant.hpp"
#include "plant/road_samples.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::plant::Plant;
using sftc::plant::PlantOptions;
using sftc::plant::RoadEvent;
using sftc::plant::RoadEventKind;
using sftc::plant::RoadOptions;
using sftc::plant::RoadSamples;
using sftc::plant::RoadTracks;
using sftc::plant::RoadType;

RoadOptions paper_road() {
  RoadOptions r;
  r.set_kinematics(r.speed_mps, kNominalVehicle.wheelbase_m());
  return r;
}

RoadOptions iso_road_with_bump() {
  RoadOptions r = paper_road();
  r.type = RoadType::kIso8608;
  r.iso8608.seed = 7;
  r.fade_in_m = 1.0;
  r.events.push_back(RoadEvent{RoadEventKind::kBump, 2.0, 0.03, 0.5, RoadTracks::kLeft});
  return r;
}

// A valve command that moves every state: a different sine per corner.
Eigen::Vector4d command_m(int n) {
  const double t = static_cast<double>(n) * 1e-4;
  return {0.004 * std::sin(9.0 * t), -0.003 * std::sin(13.0 * t), 0.002 * std::cos(7.0 * t),
          0.001 * std::sin(21.0 * t)};
}

}  // namespace

// Property: a plant reading shared samples reaches the very bits of a plant evaluating its own
// road, on the paper road and on an ISO road with an event, before and past the samples' end.
TEST_CASE("A plant on shared road samples is bit-identical to one evaluating its road",
          "[road][samples]") {
  for (const RoadOptions& road : {paper_road(), iso_road_with_bump()}) {
    const PlantOptions options;
    constexpr int kSampled = 3000, kSteps = 4000;  // the last 1000 past the samples
    auto samples = std::make_shared<RoadSamples>(road, options.step_s, kSampled);
    REQUIRE(samples->steps() == kSampled);
    Plant own(kNominalVehicle, road, options);
    Plant shared(kNominalVehicle, samples, options);
    for (int n = 0; n < kSteps; ++n) {
      own.step(command_m(n));
      shared.step(command_m(n));
      for (int i = 0; i < sftc::plant::kStates; ++i) REQUIRE(shared.state()[i] == own.state()[i]);
    }
    CHECK(own.state().norm() > 0.0);
  }
}

// Property: plants filling one started (empty) set of samples as they drive, in uneven turns,
// each reach the very bits of a plant evaluating its own road.
TEST_CASE("Plants filling shared road samples in uneven turns stay bit-identical",
          "[road][samples]") {
  const RoadOptions road = iso_road_with_bump();
  const PlantOptions options;
  constexpr int kSteps = 2500;
  auto samples = std::make_shared<RoadSamples>();
  samples->start(road, options.step_s, 2000);  // the last 500 steps past the room
  Plant own(kNominalVehicle, road, options), a(kNominalVehicle, samples, options),
      b(kNominalVehicle, samples, options);
  std::vector<sftc::plant::State> reference;
  for (int n = 0; n < kSteps; ++n) {
    own.step(command_m(n));
    reference.push_back(own.state());
  }
  int na = 0, nb = 0;
  const auto step_to = [&](Plant& p, int& n, int until) {
    for (; n < until && n < kSteps; ++n) {
      p.step(command_m(n));
      for (int i = 0; i < sftc::plant::kStates; ++i) REQUIRE(p.state()[i] == reference[n][i]);
    }
  };
  for (int turn = 1; na < kSteps || nb < kSteps; ++turn) {
    step_to(a, na, na + 7 * turn);  // a leads, then b overtakes it
    step_to(b, nb, nb + 11 * turn);
  }
  Eigen::Vector4d half, end;
  CHECK(samples->get(1999, half, end));
  CHECK_FALSE(samples->get(2000, half, end));
}

// Property: plants on their own threads filling one set of samples race for its steps and
// still each reach a plant's bits on its own road.
TEST_CASE("Plants on two threads sharing road samples stay bit-identical", "[road][samples]") {
  const RoadOptions road = paper_road();
  const PlantOptions options;
  constexpr int kSteps = 20000;
  auto samples = std::make_shared<RoadSamples>();
  samples->start(road, options.step_s, kSteps);
  Plant own(kNominalVehicle, road, options);
  for (int n = 0; n < kSteps; ++n) own.step(command_m(n));
  const auto drive = [&](Plant& p) {
    for (int n = 0; n < kSteps; ++n) p.step(command_m(n));
  };
  Plant a(kNominalVehicle, samples, options), b(kNominalVehicle, samples, options);
  std::thread other([&] { drive(a); });
  drive(b);
  other.join();
  for (int i = 0; i < sftc::plant::kStates; ++i) {
    CHECK(a.state()[i] == own.state()[i]);
    CHECK(b.state()[i] == own.state()[i]);
  }
}

// Property: a step's samples are written once: a later put of it is ignored, an unfilled step
// or one past the room reads as absent.
TEST_CASE("Road samples keep the first put of a step", "[road][samples]") {
  RoadSamples samples;
  samples.start(paper_road(), 1e-3, 4);
  Eigen::Vector4d half, end;
  CHECK_FALSE(samples.get(0, half, end));
  samples.put(0, Eigen::Vector4d::Constant(1.0), Eigen::Vector4d::Constant(2.0));
  samples.put(0, Eigen::Vector4d::Constant(3.0), Eigen::Vector4d::Constant(4.0));
  samples.put(9, Eigen::Vector4d::Constant(5.0), Eigen::Vector4d::Constant(6.0));
  REQUIRE(samples.get(0, half, end));
  CHECK(half == Eigen::Vector4d::Constant(1.0));
  CHECK(end == Eigen::Vector4d::Constant(2.0));
  CHECK_FALSE(samples.get(1, half, end));
  CHECK_FALSE(samples.get(9, half, end));
  samples.start(paper_road(), 1e-3, 4);  // a new road: nothing sampled
  CHECK_FALSE(samples.get(0, half, end));
}

// Property: the samples keep at most kMaxSteps steps, whatever the run's length asks.
TEST_CASE("Road samples are bounded in memory", "[road][samples]") {
  const RoadSamples few(paper_road(), 1e-3, 10);
  CHECK(few.steps() == 10);
  CHECK(RoadSamples(paper_road(), 1e-3, -5).steps() == 0);
  const RoadSamples many(paper_road(), 1e-3, RoadSamples::kMaxSteps * 4);
  CHECK(many.steps() == RoadSamples::kMaxSteps);
}

// Property: samples made at another step than the plant's are refused, and a bad step is named.
TEST_CASE("A plant refuses road samples of another step", "[road][samples]") {
  auto samples = std::make_shared<RoadSamples>(paper_road(), 2e-4, 10);
  CHECK_THROWS_AS(Plant(kNominalVehicle, samples, PlantOptions{}), std::invalid_argument);
  CHECK_THROWS_AS(RoadSamples(paper_road(), 0.0, 10), std::invalid_argument);
}

// Property: same_road tells the roads apart by every option that changes a height.
TEST_CASE("same_road tells roads apart by every option that changes a height", "[road][samples]") {
  const RoadOptions base = iso_road_with_bump();
  CHECK(same_road(base, base));
  std::vector<RoadOptions> others(8, base);
  others[0].rear_delay_s += 1e-9;
  others[1].speed_mps = 20.0;
  others[2].iso8608.seed = 8;
  others[3].events[0].height_m = 0.04;
  others[4].events.clear();
  others[5].type = RoadType::kPaper;
  others[6].fade_in_m = 2.0;
  others[7].iso8608.gd_n0_m3 *= 4.0;
  for (const RoadOptions& other : others) CHECK_FALSE(same_road(base, other));
  // The front axle: the same for another rear delay only.
  CHECK(same_front_axle(base, others[0]));
  for (std::size_t i = 1; i < others.size(); ++i) CHECK_FALSE(same_front_axle(base, others[i]));
}

// Property: assigning the road the samples already hold (same road, step and length) evaluates
// nothing; one that differs only in the rear delay (another wheelbase) keeps the front axle; after
// either, and after any other road, step or length, every step holds the very bits of samples
// made for that road alone. Samples a plant started are evaluated anew.
TEST_CASE("Road samples assigned their own road again keep it; another wheelbase keeps the front",
          "[road][samples]") {
  const double h = 2e-4;
  constexpr int kSteps = 3000;
  const auto holds_the_bits_of = [&](const RoadSamples& samples, const RoadOptions& road) {
    const RoadSamples alone(road, h, kSteps);
    Eigen::Vector4d half, end, half_alone, end_alone;
    for (int n = 0; n < kSteps; ++n) {
      REQUIRE(samples.get(n, half, end));
      REQUIRE(alone.get(n, half_alone, end_alone));
      for (int i = 0; i < 4; ++i) {
        REQUIRE(half[i] == half_alone[i]);
        REQUIRE(end[i] == end_alone[i]);
      }
    }
  };
  RoadOptions off = paper_road();
  off.enabled = false;
  for (const RoadOptions& road : {paper_road(), iso_road_with_bump(), off}) {
    RoadOptions longer_wheelbase = road;
    longer_wheelbase.set_kinematics(road.speed_mps, kNominalVehicle.wheelbase_m() * 1.1);
    RoadSamples samples;
    CHECK(samples.assign(road, 1e-4, kSteps));
    CHECK(samples.assign(road, h, kSteps));
    CHECK_FALSE(samples.assign(road, h, kSteps));
    holds_the_bits_of(samples, road);
    CHECK(samples.assign(longer_wheelbase, h, kSteps));
    holds_the_bits_of(samples, longer_wheelbase);
    CHECK(samples.assign(road, h, kSteps));
    holds_the_bits_of(samples, road);
    CHECK(samples.assign(road, h, kSteps - 1));
    samples.start(road, h, kSteps);  // plants fill it from here: not every step is there
    CHECK(samples.assign(road, h, kSteps));
    holds_the_bits_of(samples, road);
  }
}

// Property: a plant's road now is, bit for bit, its road's heights at its own time, also on the
// steps whose t_n + h is not (n+1)·h (the last step's end heights are then not used).
TEST_CASE("A plant's road now is its road's heights at its time, bit for bit", "[road][samples]") {
  const PlantOptions options;
  const RoadOptions road = paper_road();
  Plant plant(kNominalVehicle, road, options);
  const sftc::plant::Road reference(road);
  int inexact = 0;
  for (int n = 0; n < 3000; ++n) {
    plant.step(command_m(n));
    const double t = static_cast<double>(n) * options.step_s;
    inexact += t + options.step_s != plant.time_s() ? 1 : 0;
    const Eigen::Vector4d now = plant.road_now_m(), expected = reference.heights(plant.time_s());
    for (int i = 0; i < 4; ++i) REQUIRE(now[i] == expected[i]);
  }
  CHECK(inexact > 100);  // the case the check is about happens
}
