// WholeFile: an output is whole at its path or not there, whatever ends the writer.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../scratch_dir.hpp"
#include "experiment/whole_file.hpp"

using namespace sftc;
namespace fs = std::filesystem;

namespace {
std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("A whole file appears at its path only on commit, replacing the old one in one step",
          "[whole_file]") {
  // Property: while written only PATH.partial exists and the old PATH keeps its bytes; after
  // commit() PATH has the new bytes and no partial file is left.
  const fs::path dir = test::fresh_dir("sftc-whole-file-commit");
  const fs::path path = dir / "metrics.json";
  std::ofstream(path) << "old";
  {
    sil::WholeFile file(path.string());
    file.stream() << "new bytes";
    file.stream().flush();
    CHECK(text_of(path) == "old");
    CHECK(text_of(dir / "metrics.json.partial") == "new bytes");
    file.commit();
  }
  CHECK(text_of(path) == "new bytes");
  CHECK_FALSE(fs::exists(dir / "metrics.json.partial"));
  fs::remove_all(dir);
}

TEST_CASE("A whole file that is never committed leaves no partial file and the old path alone",
          "[whole_file]") {
  // Property: a writer destroyed without commit() (an error, a run that ended early) removes its
  // partial file, and a stale partial file of a killed writer is replaced, not appended to.
  const fs::path dir = test::fresh_dir("sftc-whole-file-abandon");
  const fs::path path = dir / "bus.log";
  std::ofstream(dir / "bus.log.partial") << "a killed writer's torn bytes";
  {
    sil::WholeFile file(path.string());
    CHECK(text_of(dir / "bus.log.partial").empty());
    file.stream() << "half a log";
  }
  CHECK_FALSE(fs::exists(path));
  CHECK_FALSE(fs::exists(dir / "bus.log.partial"));
  sil::write_whole_file(path.string(), [](std::ostream& out) { out << "whole"; });
  CHECK(text_of(path) == "whole");
  CHECK_THROWS_AS(sil::write_whole_file(path.string(),
                                        [](std::ostream&) { throw std::runtime_error("mid-way"); }),
                  std::runtime_error);
  CHECK(text_of(path) == "whole");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  CHECK(files == 1);
  fs::remove_all(dir);
}

TEST_CASE("A whole file per writer does not share its partial file, and errors name the file",
          "[whole_file]") {
  // Property: kPerWriter partial names differ from PATH.partial (writers racing on one path do
  // not write into one file); an unwritable path throws with the path named; a stale partial
  // link is replaced. (A full disk: tests/faults/faults.sh full_disk.)
  const fs::path dir = test::fresh_dir("sftc-whole-file-errors");
  const fs::path path = dir / "plan.json";
  {
    sil::WholeFile a(path.string(), sil::WholeFile::Partial::kPerWriter);
    CHECK(a.partial_path() != path.string() + ".partial");
    CHECK(a.partial_path().rfind(path.string() + ".partial.", 0) == 0);
    a.stream() << "a";
    a.commit();
  }
  CHECK(text_of(path) == "a");
  try {
    sil::WholeFile missing((dir / "no-such-folder" / "x.json").string());
    FAIL("opened a file in a missing folder");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("cannot write") && Catch::Contains("no-such-folder"));
  }
  // A stale partial that is a link is replaced, not written through (here into /dev/full).
  fs::create_symlink("/dev/full", dir / "full.partial");
  {
    sil::WholeFile full((dir / "full").string());
    full.stream() << "x";
    full.commit();
  }
  CHECK(text_of(dir / "full") == "x");
  fs::remove_all(dir);
}
