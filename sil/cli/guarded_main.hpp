#pragma once
// The command-line layer's last catch: every command's main runs its body through this, so no
// exception of the layers below escapes main (it would abort without a message).
#include <exception>
#include <iostream>

namespace sftc::sil {

template <typename Run>
int guarded_main(const char* who, Run run, int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << who << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace sftc::sil
