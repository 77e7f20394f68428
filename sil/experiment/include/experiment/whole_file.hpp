#pragma once
// A file that is whole or absent: the one way the host tools write an output a reader may open
// while the writer runs or after it was killed (trace files, bus.log, metrics, campaign files).
#include <cstddef>
#include <fstream>
#include <functional>
#include <string>

namespace sftc::sil {

/// Written as PATH.partial and renamed onto PATH by commit(); a WholeFile destroyed without
/// commit() (an error, a run that ended early) removes its partial file, so PATH is never torn.
/// Errors throw std::runtime_error naming the file.
class WholeFile {
 public:
  /// kShared: PATH.partial, a stale one from a killed writer is replaced. kPerWriter:
  /// PATH.partial.<pid>.<thread>, for writers that may race on one PATH (campaign shards).
  enum class Partial { kShared, kPerWriter };

  /// Opens the partial file (removed first, not truncated: truncating a cached file frees its
  /// pages inside the open). `buffer`, if given, is the stream's buffer of `buffer_bytes`.
  explicit WholeFile(std::string path, Partial partial = Partial::kShared, char* buffer = nullptr,
                     std::size_t buffer_bytes = 0);
  ~WholeFile();
  WholeFile(const WholeFile&) = delete;
  WholeFile& operator=(const WholeFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& partial_path() const { return partial_; }
  /// Flushes, checks the stream and renames the file onto PATH: it is whole there on return.
  void commit();

 private:
  std::string path_, partial_;
  std::ofstream out_;
  bool committed_ = false;
};

/// PATH written whole by `write` (a WholeFile committed once `write` returns).
void write_whole_file(const std::string& path, const std::function<void(std::ostream&)>& write,
                      WholeFile::Partial partial = WholeFile::Partial::kShared);

}  // namespace sftc::sil
