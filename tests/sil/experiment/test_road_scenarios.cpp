// The road scenarios end to end in process: the [road] table and --road, the conventional car,
// seeds, and the ride block being only where a road is.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../scratch_dir.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "experiment/run_options.hpp"
#include "experiment/scenario_file.hpp"

using namespace sftc;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {
sil::Scenario short_road(const std::string& name, double duration_s = 2.0) {
  sil::Scenario s = *sil::builtin_scenario(name);
  s.duration_s = duration_s;
  return s;
}
sil::RunResult run(const sil::Scenario& s, const std::string& controller, std::uint64_t seed) {
  return sil::run_in_process(
      sil::run_config(sil::make_experiment(s, controller, seed, 1.0 / 30.0, 1e-3, {})));
}
}  // namespace

TEST_CASE("A [road] table sets every road type's options", "[scenario][road]") {
  // Property: the documented keys land in RoadOptions, and a road turns bump stops and lift-off on.
  const auto iso = sil::parse_scenario_text(
      "[road]\ntype = \"iso8608\"\nspeed_mps = 20\nclass = \"D\"\nwaviness = 2.5\nseed = 7\n"
      "band = [0.02, 2.0]\ntracks = \"coherent\"\n",
      "r.toml");
  const plant::RoadOptions& r = iso.scenario.road;
  CHECK(r.type == plant::RoadType::kIso8608);
  CHECK(r.speed_mps == 20.0);
  CHECK(r.iso8608.gd_n0_m3 == *plant::iso8608_class_gd_n0('D'));
  CHECK(r.iso8608.waviness == 2.5);
  CHECK(r.iso8608.band_low_cpm == 0.02);
  CHECK(r.iso8608.band_high_cpm == 2.0);
  CHECK(r.iso8608.tracks == plant::TrackCoherence::kCoherent);
  CHECK(iso.seed == std::uint64_t{7});
  CHECK(iso.scenario.road_seeded);
  CHECK(iso.scenario.plant.bump_stop.enabled);
  CHECK(iso.scenario.plant.tyre_lift_off);

  const auto bump = sil::parse_scenario_text(
      "[road]\ntype = \"pothole\"\nheight_m = 0.03\nlength_m = 0.8\nstart_m = 5\ntrack = "
      "\"right\"\n[plant]\nbump_stop = false\ntravel_limit_m = 0.1\n",
      "r.toml");
  REQUIRE(bump.scenario.road.events.size() == 1);
  const plant::RoadEvent& e = bump.scenario.road.events[0];
  CHECK(e.kind == plant::RoadEventKind::kPothole);
  CHECK(e.height_m == 0.03);
  CHECK(e.length_m == 0.8);
  CHECK(e.start_m == 5.0);
  CHECK(e.tracks == plant::RoadTracks::kRight);
  CHECK_FALSE(bump.scenario.plant.bump_stop.enabled);
  CHECK(bump.scenario.plant.bump_stop.travel_limit_m == 0.1);

  // The paper's road keeps its keys and leaves the paper's car alone.
  const auto paper = sil::parse_scenario_text("[road]\nomega_scale = \"one\"\n", "p.toml");
  CHECK(paper.scenario.road.type == plant::RoadType::kPaper);
  CHECK(paper.scenario.road.omega_scale == 1.0);
  CHECK_FALSE(paper.scenario.plant.bump_stop.enabled);
  CHECK_FALSE(sil::is_road_scenario(paper.scenario));
}

TEST_CASE("Bad [road] keys and values give FILE:LINE:COL errors", "[scenario][road]") {
  // Property: every mistake names the file, line and column, the key and the expected form.
  const auto err = [](const std::string& text) {
    try {
      sil::parse_scenario_text(text, "bad.toml");
    } catch (const sil::ScenarioFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(err("[road]\ntype = \"gravel\"\n"),
             StartsWith("bad.toml:2:8: 'road.type' must be \"paper\", \"iso8608\""));
  CHECK_THAT(err("[road]\ntype = \"iso8608\"\nklass = \"C\"\n"),
             StartsWith("bad.toml:3:1: unknown key 'road.klass'"));
  CHECK(err("[road]\ntype = \"iso8608\"\nclass = \"J\"\n") ==
        "bad.toml:3:9: 'road.class' must be a class \"A\" … \"H\", got 'J'");
  CHECK_THAT(err("[road]\ntype = \"iso8608\"\nband = [2.0, 0.5]\n"),
             StartsWith("bad.toml:3:8: 'road.band' must be [n_lo, n_hi]"));
  CHECK_THAT(err("[road]\ntype = \"iso8608\"\nclass = \"C\"\ngd_n0 = 1e-4\n"),
             StartsWith("bad.toml:4:9: 'road.gd_n0' and 'road.class' both"));
  CHECK_THAT(err("[road]\ntype = \"iso8608\"\ntracks = \"same\"\n"),
             StartsWith("bad.toml:3:10: 'road.tracks' must be"));
  CHECK_THAT(err("[road]\ntype = \"bump\"\nheight_m = -0.05\n"),
             StartsWith("bad.toml:3:12: 'road.height_m' must be a height in m in (0, 1]"));
  CHECK_THAT(err("[road]\ntype = \"bump\"\ntrack = \"middle\"\n"),
             StartsWith("bad.toml:3:9: 'road.track' must be \"both\", \"left\" or \"right\""));
  CHECK_THAT(err("[road]\ntype = \"bump\"\nclass = \"C\"\n"),
             StartsWith("bad.toml:3:9: 'road.class' applies to type = iso8608 only"));
  CHECK_THAT(err("[road]\nspeed_mps = 0\n"), StartsWith("bad.toml:2:13: 'road.speed_mps' must be"));
  CHECK_THAT(err("[road]\ntype = \"profile\"\n"),
             StartsWith("bad.toml:2:8: type = \"profile\" needs 'road.file'"));
  CHECK_THAT(err("[plant]\ntyre_lift_off = 1\n"),
             StartsWith("bad.toml:2:17: 'plant.tyre_lift_off' must be true or false"));
}

TEST_CASE("A profile road file is read relative to the scenario file, its errors keep FILE:LINE",
          "[scenario][road]") {
  // Property: file = "x.csv" resolves beside the scenario; a bad CSV line is named through it.
  namespace fs = std::filesystem;
  const fs::path dir = test::fresh_dir("sftc_test_road_profile");
  std::ofstream(dir / "good.csv") << "distance_m,left_m,right_m\n0,0,0\n1,0.01,0.02\n2,0,0\n";
  std::ofstream(dir / "bad.csv") << "distance_m,left_m,right_m\n0,0,0\n1,zero,0\n";
  std::ofstream(dir / "good.toml") << "[road]\ntype = \"profile\"\nfile = \"good.csv\"\n";
  std::ofstream(dir / "bad.toml") << "[road]\ntype = \"profile\"\nfile = \"bad.csv\"\n";
  const auto sf = sil::load_scenario_file((dir / "good.toml").string());
  REQUIRE(sf.scenario.road.profile != nullptr);
  CHECK(sf.scenario.road.type == plant::RoadType::kProfile);
  REQUIRE_THROWS_WITH(
      sil::load_scenario_file((dir / "bad.toml").string()),
      StartsWith((dir / "bad.toml").string() + ":3:8: 'road.file': ") && Contains("bad.csv:3:"));
  // --road takes a relative file from the working directory, folders included.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.parent_path());
  sil::Scenario sc = *sil::builtin_scenario("nominal");
  std::optional<std::uint64_t> seed;
  const std::string rel = dir.filename().string() + "/good.csv";
  CHECK_NOTHROW(sil::apply_road_spec("profile,file=" + rel, sc, seed));
  fs::current_path(cwd);
  CHECK(sc.road.profile != nullptr);
}

TEST_CASE("A road spec (--road) replaces the scenario's road, a bad one names --road",
          "[scenario][road]") {
  // Property: the short form gives the same road as the [road] table; mistakes are usage errors.
  sil::RunOptions o;
  o.scenario = "nominal";
  o.controller = "apid-smc";
  o.road = "iso8608:B,speed_mps=30,seed=5";
  const sil::Experiment e = sil::resolve_experiment(o);
  CHECK(e.scenario.road.type == plant::RoadType::kIso8608);
  CHECK(e.scenario.road.iso8608.gd_n0_m3 == *plant::iso8608_class_gd_n0('B'));
  CHECK(e.scenario.road.speed_mps == 30.0);
  CHECK(e.seed == 5);
  CHECK(e.scenario.plant.tyre_lift_off);
  o.road = "bump,track=left,height_m=0.08";
  const sil::Experiment b = sil::resolve_experiment(o);
  REQUIRE(b.scenario.road.events.size() == 1);
  CHECK(b.scenario.road.events[0].tracks == plant::RoadTracks::kLeft);
  CHECK(b.scenario.road.events[0].height_m == 0.08);
  o.road = "iso8608:Z";
  REQUIRE_THROWS_AS(sil::resolve_experiment(o), sil::UsageError);
  REQUIRE_THROWS_WITH(sil::resolve_experiment(o), StartsWith("--road iso8608:Z:3:9: 'road.class'"));
}

TEST_CASE("Conventional runs the plant with its actuators removed", "[road][conventional]") {
  // Property: the variant name sets PlantOptions::actuators_removed (the passive reference keeps
  // its actuators): no actuator force, no hydraulic power, and a ride unlike the locked car's.
  const sil::Scenario s = short_road("iso-c-20");
  const sil::Experiment e = sil::make_experiment(s, "conventional", 1, 1.0 / 30.0, 1e-3, {});
  CHECK(sil::run_config(e).scenario.plant.actuators_removed);
  CHECK_FALSE(sil::passive_config(e).scenario.plant.actuators_removed);
  CHECK(sil::conventional_config(e).scenario.plant.actuators_removed);
  CHECK_FALSE(sil::run_config(sil::make_experiment(s, "passive", 1, 1.0 / 30.0, 1e-3, {}))
                  .scenario.plant.actuators_removed);
  const sil::RunResult conv = run(s, "conventional", 1);
  const sil::RunResult locked = run(s, "passive", 1);
  REQUIRE(conv.ride);
  REQUIRE(locked.ride);
  CHECK(conv.ride->power_mean_w == 0.0);
  CHECK(conv.ride->power_peak_w == 0.0);
  for (double f : conv.ride->actuator_force_rms_n) CHECK(f == 0.0);
  for (double f : locked.ride->actuator_force_rms_n) CHECK(f > 100.0);
  // Springs and dampers only: the travel is far larger than on the locked struts.
  CHECK(conv.ride->travel_rms_m[0] > 5.0 * locked.ride->travel_rms_m[0]);
  CHECK(conv.ride->wk_rms_cg_mps2 != Approx(locked.ride->wk_rms_cg_mps2).epsilon(0.05));
}

TEST_CASE("Road scenarios are reproducible from the seed, and the seed picks the road",
          "[road][seed]") {
  // Property: the same seed gives the same trace bit for bit; another seed another road.
  const sil::Scenario s = short_road("iso-b-10", 1.0);
  const sil::RunResult a = run(s, "apid-smc", 2), b = run(s, "apid-smc", 2),
                       c = run(s, "apid-smc", 3);
  REQUIRE(a.trace.size() == b.trace.size());
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    same = same && a.trace[i].road_m == b.trace[i].road_m && a.trace[i].x == b.trace[i].x;
    differs = differs || a.trace[i].road_m != c.trace[i].road_m;
  }
  CHECK(same);
  CHECK(differs);
  CHECK(a.ride->wk_rms_cg_mps2 == b.ride->wk_rms_cg_mps2);
  // The record carries the road seed.
  const sil::Experiment e = sil::make_experiment(s, "apid-smc", 2, 1.0 / 30.0, 1e-3, {});
  CHECK(sil::make_record(e, a, sil::compute_metrics(a.trace), nullptr).seed == std::uint64_t{2});
}

TEST_CASE("Built-in road scenarios have bump stops and lift-off, the paper's have no ride block",
          "[road][scenario]") {
  // Property: every listed road scenario resolves, with bump stops and lift-off on; the paper's
  // scenarios stay as they were (no road, no stops) and their runs carry no ride criteria.
  int n = 0;
  for (const char* const* name = sil::builtin_road_scenario_names(); *name != nullptr; ++name) {
    const auto s = sil::builtin_scenario(*name);
    REQUIRE(s);
    CHECK(sil::is_road_scenario(*s));
    CHECK(s->plant.bump_stop.enabled);
    CHECK(s->plant.tyre_lift_off);
    ++n;
  }
  CHECK(n == 15);
  CHECK(sil::builtin_scenario("iso-d-30")->road.speed_mps == 30.0);
  CHECK(sil::builtin_scenario("bump-left-10")->road.events.at(0).tracks ==
        plant::RoadTracks::kLeft);
  CHECK_FALSE(sil::builtin_scenario("iso-e-10"));
  CHECK_FALSE(sil::builtin_scenario("iso-c-25"));
  for (const char* const* name = sil::builtin_scenario_names(); *name != nullptr; ++name) {
    const auto s = sil::builtin_scenario(*name);
    CHECK_FALSE(sil::is_road_scenario(*s));
    CHECK_FALSE(s->plant.bump_stop.enabled);
    CHECK_FALSE(s->plant.tyre_lift_off);
  }
  sil::Scenario nominal = *sil::builtin_scenario("nominal");
  nominal.duration_s = 0.2;
  CHECK_FALSE(run(nominal, "apid-smc", 1).ride);
}
