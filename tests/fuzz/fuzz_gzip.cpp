// libFuzzer: the gzip path of sil/frame_source.hpp. The input read plain and read after gzip
// compression must give the same frames and the same error, unless the input is itself gzip; the
// input read as a gzip stream (magic prepended) must not crash and must end in frames or an error.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "canlog/frame_source.hpp"
#include "fuzz_frame_checks.hpp"

namespace {
std::vector<sftc::sil::LoggedFrame> read(const std::string& bytes, std::string& error) {
  std::vector<sftc::sil::LoggedFrame> out;
  auto source = sftc::sil::memory_frame_source(bytes, "fuzz", error);
  if (!source) return out;
  sftc::sil::LoggedFrame f;
  while (source->next(f) && out.size() < 10000) out.push_back(f);
  error = source->error();
  return out;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string plain(reinterpret_cast<const char*>(data), size);
  std::string gz(compressBound(static_cast<uLong>(size)) + 32, '\0');
  z_stream z{};
  // A 512-byte window and the smallest hash (memLevel 1): ~4 KB of deflate state instead of
  // ~270 KB per run (allocation was most of a run's time); any window is valid gzip to inflate.
  if (deflateInit2(&z, 1, Z_DEFLATED, 9 + 16, 1, Z_DEFAULT_STRATEGY) != Z_OK) return 0;
  z.next_in = const_cast<Bytef*>(data);
  z.avail_in = static_cast<uInt>(size);
  z.next_out = reinterpret_cast<Bytef*>(&gz[0]);
  z.avail_out = static_cast<uInt>(gz.size());
  const int rc = deflate(&z, Z_FINISH);
  gz.resize(z.total_out);
  deflateEnd(&z);
  sftc::fuzz::require(rc == Z_STREAM_END);
  std::string e1, e2, e3;
  const auto a = read(plain, e1);
  const auto b = read(gz, e2);
  read(std::string("\x1f\x8b", 2) + plain, e3);  // garbage after the magic: a gzip error, no crash
  // Input that is itself gzip is unwrapped once in `a` and only down to itself in `b` (one layer,
  // as zcat does), so the two readings differ by design; both must still end without a crash.
  if (size >= 2 && data[0] == 0x1FU && data[1] == 0x8BU) return 0;
  sftc::fuzz::require(a.size() == b.size() && e1 == e2);
  for (std::size_t k = 0; k < a.size(); ++k) {
    sftc::fuzz::require(a[k].time_ns == b[k].time_ns && a[k].frame.id == b[k].frame.id &&
                        a[k].frame.len == b[k].frame.len);
  }
  return 0;
}
