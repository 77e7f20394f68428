#pragma once
// A test's own empty folder under the system's temporary directory.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace sftc::test {

/// TMP/NAME-PID, emptied and made: the process id keeps concurrent test runs apart.
inline std::filesystem::path fresh_dir(const std::string& name) {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace sftc::test
