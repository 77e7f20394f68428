// The pre-scan that keeps toml++ from recursing into absurdly dotted keys.
#include <catch2/catch.hpp>
#include <string>

#include "experiment/scenario_file.hpp"
#include "experiment/toml_key_depth.hpp"

using namespace sftc;
using Catch::Matchers::StartsWith;

namespace {
std::string dotted(std::size_t parts) {
  std::string key = "a";
  for (std::size_t i = 1; i < parts; ++i) key += ".a";
  return key;
}
}  // namespace

TEST_CASE("A scenario key of 50 000 dotted parts is refused with file, line and column") {
  // Property: the file fails as a usage error naming where the key starts, instead of overflowing
  // the stack inside the TOML parser.
  const std::string text = "name = \"x\"\n\n  " + dotted(50000) + " = 1\n";
  REQUIRE_THROWS_WITH(sil::parse_scenario_text(text, "deep.toml"),
                      StartsWith("deep.toml:3:3: a key of more than 64 dotted parts"));
}

TEST_CASE("Deep keys are found in table headers and inline tables, not in strings or values") {
  // Property: every place TOML has a key is scanned; dots in strings, comments, floats and
  // arrays of floats never count.
  CHECK(sil::find_deep_toml_key("[" + dotted(70) + "]\n", 64).line == 1);
  CHECK(sil::find_deep_toml_key("[[" + dotted(70) + "]]\n", 64).parts == 65);
  CHECK(sil::find_deep_toml_key("x = 1\ny = { b = 2, " + dotted(70) + " = 1 }\n", 64).line == 2);
  CHECK(sil::find_deep_toml_key("x = { p = { " + dotted(70) + " = 1 } }\n", 64).column == 13);
  CHECK(sil::find_deep_toml_key("\"q.q\"." + dotted(64) + " = 1\n", 64).parts == 65);
  std::string floats = "v = [";
  for (int i = 0; i < 500; ++i) floats += "0.5, ";
  floats += "\n  1.5]\n";
  CHECK(sil::find_deep_toml_key(floats, 64).parts == 0);
  CHECK(sil::find_deep_toml_key("s = \"" + dotted(500) + "\" # " + dotted(500) + "\n", 64).parts ==
        0);
  CHECK(sil::find_deep_toml_key("s = '''\n" + dotted(500) + "\n'''\nt = 1\n", 64).parts == 0);
  CHECK(sil::find_deep_toml_key("[plant]\nbump_stop.travel_limit_m = 0.1\n", 64).parts == 0);
}
