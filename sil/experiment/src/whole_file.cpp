#include "experiment/whole_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <utility>

namespace sftc::sil {
namespace {
std::string partial_name(const std::string& path, WholeFile::Partial partial) {
  if (partial == WholeFile::Partial::kShared) return path + ".partial";
  return path + ".partial." + std::to_string(getpid()) + "." +
         std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
}

/// errno's text where the stream left one, else what failed.
std::string reason() {
  return errno != 0 ? std::strerror(errno) : "write failed";
}
}  // namespace

WholeFile::WholeFile(std::string path, Partial partial, char* buffer, std::size_t buffer_bytes)
    : path_(std::move(path)), partial_(partial_name(path_, partial)) {
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
  if (buffer != nullptr)
    out_.rdbuf()->pubsetbuf(buffer, static_cast<std::streamsize>(buffer_bytes));
  errno = 0;
  out_.open(partial_, std::ios::binary);
  if (!out_) throw std::runtime_error("cannot write " + partial_ + ": " + reason());
}

WholeFile::~WholeFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
}

void WholeFile::commit() {
  errno = 0;
  out_.flush();
  if (out_) out_.close();
  if (!out_) throw std::runtime_error("cannot write " + partial_ + ": " + reason());
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) {
    throw std::runtime_error("cannot write " + path_ + ": cannot rename " + partial_ +
                             " into place: " + ec.message());
  }
  committed_ = true;
}

void write_whole_file(const std::string& path, const std::function<void(std::ostream&)>& write,
                      WholeFile::Partial partial) {
  WholeFile file(path, partial);
  write(file.stream());
  file.commit();
}

}  // namespace sftc::sil
