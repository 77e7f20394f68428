#pragma once
// Buffered input for the streaming log readers (private to sil/src): a file descriptor or bytes in
// memory, gzip undone on the fly when the data starts with its magic (zlib's inflate, so a .gz of
// any format reads like the plain file), served as lines or as exact byte runs from one large
// buffer. No iostreams, no allocation per line.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sftc::sil::detail {

/// Raw bytes: read() returns the count, 0 at the end, -1 on error (error() says why).
class RawInput {
 public:
  virtual ~RawInput() = default;
  virtual long read(char* dst, std::size_t n) = 0;
  /// How many bytes this input will give at most, when known (memory), else 0: buffers are sized
  /// to it, so a reader of a short input allocates little (the fuzz targets' inputs are tiny).
  virtual std::size_t size_hint() const { return 0; }
  const std::string& error() const { return error_; }

 protected:
  std::string error_;
};

std::unique_ptr<RawInput> open_fd_input(int fd, bool owned);
std::unique_ptr<RawInput> open_memory_input(std::string_view data);
/// Wraps `raw`: inflates when its first bytes are gzip's magic, else passes through.
std::unique_ptr<RawInput> open_maybe_gzip(std::unique_ptr<RawInput> raw);

/// One buffer over a RawInput, for text lines or binary records.
class BufferedInput {
 public:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  static constexpr std::size_t kMaxLine = std::size_t{1} << 20;

  explicit BufferedInput(std::unique_ptr<RawInput> in)
      : in_(std::move(in)), chunk_(chunk_for(in_->size_hint())), buf_(2 * chunk_) {}

  /// The first bytes of the (decompressed) data, at most n, without consuming them.
  std::string_view peek(std::size_t n);
  /// The next line without its '\n' (and '\r'); false at the end or on error (error()). A UTF-8
  /// byte-order mark before the first line is not part of it (editors on Windows write one).
  bool next_line(std::string_view& line);
  /// Exactly n bytes (n <= kChunk); false at a short end (then got() says how many) or error.
  bool take(std::size_t n, const char*& bytes);
  /// Bytes consumed so far.
  std::uint64_t offset() const { return consumed_ + pos_; }
  std::size_t got() const { return end_ - pos_; }
  const std::string& error() const { return error_; }
  /// The error is the next line's length: text readers put their line number before it.
  bool line_too_long() const { return line_too_long_; }

 private:
  bool fill(std::size_t want);  ///< at least want bytes at pos_ unless the input ends
  void skip_byte_order_mark();
  static std::size_t chunk_for(std::size_t hint) {
    if (hint == 0 || hint >= kChunk) return kChunk;
    return hint < 256 ? 256 : hint;  // one read gives it all and a second sees the end
  }

  std::unique_ptr<RawInput> in_;
  std::size_t chunk_;  ///< bytes per read: kChunk, or less for a short input
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t consumed_ = 0;  ///< bytes dropped from the front of buf_ so far
  bool eof_ = false;
  bool mark_checked_ = false;
  bool line_too_long_ = false;
  std::string error_;
};

}  // namespace sftc::sil::detail
