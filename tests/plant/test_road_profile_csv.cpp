// Measured road profiles from CSV (plant/road_profile_csv.hpp): resampling and file:line errors.
#include <catch2/catch.hpp>
#include <memory>
#include <sstream>

#include "plant/road.hpp"
#include "plant/road_profile_csv.hpp"

namespace {

using Catch::Matchers::Equals;
using sftc::plant::RoadFileError;
using sftc::plant::TrackTable;

TrackTable parse(const std::string& text) {
  std::istringstream in(text);
  return sftc::plant::parse_road_profile_csv(in, "road.csv");
}

}  // namespace

// Property: heights between the file's samples are linearly interpolated on both tracks, the right
// track feeds fr and rr, and the road holds the last sample after the end.
TEST_CASE("Road profile is resampled by linear interpolation", "[road][profile]") {
  sftc::plant::RoadOptions r;
  r.type = sftc::plant::RoadType::kProfile;
  r.fade_in_m = 0.0;
  r.set_kinematics(1.0, 3.1);
  r.profile = std::make_shared<const TrackTable>(
      parse("distance_m,left_m,right_m\n0,0,0\n0.5,0.01,-0.02\n1.5,0.03,0.0\n"));
  const sftc::plant::Road road(r);
  CHECK(road.left_m(0.25) == Approx(0.005).margin(1e-15));
  CHECK(road.right_m(1.0) == Approx(-0.01).margin(1e-15));
  CHECK(road.heights(1.0)[0] == Approx(-0.01).margin(1e-15));
  CHECK(road.heights(1.0)[1] == Approx(0.02).margin(1e-15));
  CHECK(road.left_m(100.0) == Approx(0.03).margin(1e-15));
}

// Property: each kind of bad file names the file, the line and what was expected.
TEST_CASE("Road profile errors give file:line and what was expected", "[road][profile]") {
  CHECK_THROWS_WITH(parse(""),
                    Equals("road.csv:1: expected the header 'distance_m,left_m,right_m', got an "
                           "empty file"));
  CHECK_THROWS_WITH(parse("x,y,z\n0,0,0\n"),
                    Equals("road.csv:1: expected the header 'distance_m,left_m,right_m', got "
                           "'x,y,z'"));
  CHECK_THROWS_WITH(parse("distance_m,left_m,right_m\n0,0,0\n1,abc,0\n"),
                    Equals("road.csv:3: expected a finite number for left_m, got 'abc'"));
  CHECK_THROWS_WITH(parse("distance_m,left_m,right_m\n0,0,0\n1,0\n"),
                    Equals("road.csv:3: expected 3 fields 'distance_m,left_m,right_m', got 2"));
  CHECK_THROWS_WITH(
      parse("distance_m,left_m,right_m\n0,0,0\n1,0,0\n1,0,0\n"),
      Equals("road.csv:4: expected distance_m greater than the previous line's, got 1"));
  CHECK_THROWS_WITH(parse("distance_m,left_m,right_m\n0,0,0\n"),
                    Equals("road.csv:2: expected at least two samples after the header"));
  CHECK_THROWS_AS(parse("distance_m,left_m,right_m\n-1,0,0\n1,0,0\n"), RoadFileError);
}

// Property: an unreadable file is a RoadFileError naming the path.
TEST_CASE("Road profile from a missing file is a RoadFileError", "[road][profile]") {
  CHECK_THROWS_WITH(sftc::plant::load_road_profile_csv("/nonexistent/road.csv"),
                    Equals("/nonexistent/road.csv:0: expected a readable road profile file"));
}
