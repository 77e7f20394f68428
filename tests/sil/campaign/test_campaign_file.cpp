// Campaign files are checked whole before any run: every error names FILE:LINE.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "../scratch_dir.hpp"
#include "campaign/campaign_file.hpp"
#include "campaign/plan.hpp"
#include "report/campaign_report.hpp"

using namespace sftc::sil;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_campaign_text(text, "c.toml", ".");
  } catch (const CampaignFileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("an unknown key in a campaign file fails with its file and line") {
  // Property: a misspelt key is an error at its own line, not silently ignored.
  const std::string err =
      error_of("scenarios = [\"nominal\"]\ncontrollers = [\"apid-smc\"]\nseed = \"1..3\"\n");
  CHECK(err.rfind("c.toml:3:", 0) == 0);
  CHECK(err.find("unknown key 'seed'") != std::string::npos);
}

TEST_CASE("an empty seed range fails with its file and line") {
  // Property: "B..A" with B > A is refused where it is written.
  const std::string err =
      error_of("scenarios = [\"nominal\"]\ncontrollers = [\"apid-smc\"]\n\nseeds = \"10..3\"\n");
  CHECK(err.rfind("c.toml:4:", 0) == 0);
  CHECK(err.find("empty") != std::string::npos);
}

TEST_CASE("a scenario file that fails to parse fails at the campaign entry and its own line") {
  // Property: the message leads to both files: the campaign's entry and the scenario's line.
  const auto dir = sftc::test::fresh_dir("sftc_campaign_file_test");
  std::ofstream(dir / "bad.toml") << "duration_s = 5\n[road]\ntype = \"moon\"\n";
  std::string err;
  try {
    parse_campaign_text("scenarios = [\"nominal\",\n  \"bad.toml\"]\ncontrollers = [\"passive\"]\n",
                        "c.toml", dir.string());
  } catch (const CampaignFileError& e) {
    err = e.what();
  }
  CHECK(err.rfind("c.toml:2:3:", 0) == 0);
  CHECK(err.find("bad.toml:3:") != std::string::npos);
}

TEST_CASE("a sweep value that is no valid --set fails at the value") {
  // Property: each sweep value is checked as the run would take it, before any run.
  const std::string err = error_of(
      "scenarios = [\"nominal\"]\ncontrollers = [\"apid-smc\"]\n[sweep]\n"
      "\"apid.kp0\" = [1000, 2000]\n\"no.such_key\" = [1]\n");
  CHECK(err.rfind("c.toml:5:", 0) == 0);
}

TEST_CASE("a key of more dotted parts than the guard allows fails at its line and column") {
  // Property: a deep key is refused by the scan before toml++ recurses into it (no stack overflow).
  std::string deep = "  x";
  for (int i = 0; i < 100000; ++i) deep += ".x";
  const std::string err =
      error_of("scenarios = [\"nominal\"]\ncontrollers = [\"apid-smc\"]\n" + deep + " = 1\n");
  CHECK(err.rfind("c.toml:3:3:", 0) == 0);
  CHECK(err.find("more than 64 dotted parts") != std::string::npos);
}

TEST_CASE("the plan gives every run a stable id and the command that reproduces it") {
  // Property: ids name controller, scenario, seed and sweep point; the grid is the product.
  const CampaignSpec spec = parse_campaign_text(
      "scenarios = [\"nominal\", \"fault-rl\"]\ncontrollers = [\"passive\", \"apid-smc\"]\n"
      "seeds = [4, 7]\nduration_s = 1.5\n[sweep]\n\"apid.kp0\" = [1000, 2000.5]\n",
      "c.toml", ".");
  const Plan plan = make_plan(spec);
  // nominal is deterministic (one run per controller), fault-rl seeded: (1 + 2) × 2 × 2 points.
  REQUIRE(plan.size() == 12);
  CHECK(plan.run(0).id == "passive/nominal/seed-0/apid.kp0=1000");
  CHECK(plan.run(11).id == "apid-smc/fault-rl/seed-7/apid.kp0=2000.5");
  CHECK(plan.run(11).reproduce ==
        "sftc-sil run --scenario fault-rl --controller apid-smc --seed 7 --duration 1.5 --set "
        "apid.kp0=2000.5");
  CHECK(make_plan(spec).fingerprint == plan.fingerprint);
}

TEST_CASE("the Wilson lower bound matches the closed form") {
  // Property: 95 % Wilson bound of 99/100 is 0.9455 (textbook value), of 0/n is 0, n/n below 1.
  CHECK(wilson_lower_bound(99, 100) == Approx(0.9455).margin(1e-4));
  CHECK(wilson_lower_bound(0, 10) == 0.0);
  CHECK(wilson_lower_bound(10, 10) == Approx(0.7225).margin(1e-4));
}

TEST_CASE("quantiles interpolate between order statistics as numpy does") {
  // Property: type-7 quantiles: p5 of 1..5 is 1.2, the median of an even count the mean.
  const std::vector<double> v{1, 2, 3, 4, 5};
  CHECK(quantile_sorted(v, 0.05) == Approx(1.2));
  CHECK(quantile_sorted(v, 0.5) == Approx(3.0));
  CHECK(quantile_sorted({1, 2, 3, 4}, 0.5) == Approx(2.5));
}
