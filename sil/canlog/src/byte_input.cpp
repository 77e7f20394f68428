#include "byte_input.hpp"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace sftc::sil::detail {
namespace {

class FdInput final : public RawInput {
 public:
  FdInput(int fd, bool owned) : fd_(fd), owned_(owned) {}
  ~FdInput() override {
    if (owned_) ::close(fd_);
  }
  FdInput(const FdInput&) = delete;
  FdInput& operator=(const FdInput&) = delete;
  long read(char* dst, std::size_t n) override {
    for (;;) {
      const ssize_t got = ::read(fd_, dst, n);
      if (got >= 0) return static_cast<long>(got);
      if (errno != EINTR) {
        error_ = std::strerror(errno);
        return -1;
      }
    }
  }

 private:
  int fd_;
  bool owned_;
};

class MemoryInput final : public RawInput {
 public:
  explicit MemoryInput(std::string_view data) : data_(data) {}
  std::size_t size_hint() const override { return data_.size() + 1; }
  long read(char* dst, std::size_t n) override {
    const std::size_t k = std::min(n, data_.size() - pos_);
    std::memcpy(dst, data_.data() + pos_, k);
    pos_ += k;
    return static_cast<long>(k);
  }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
};

/// gzip (one or more members, as `cat a.gz b.gz` makes) decompressed on the fly.
class GzipInput final : public RawInput {
 public:
  GzipInput(std::unique_ptr<RawInput> raw, std::string head)
      : raw_(std::move(raw)), in_(in_size(raw_->size_hint())) {
    std::memcpy(in_.data(), head.data(), head.size());
    z_.next_in = reinterpret_cast<Bytef*>(in_.data());
    z_.avail_in = static_cast<uInt>(head.size());
    ok_ = inflateInit2(&z_, 15 + 16) == Z_OK;
    if (!ok_) error_ = "gzip: cannot initialise zlib";
  }
  ~GzipInput() override { inflateEnd(&z_); }
  /// Unknown: the output of a short input may still be long (deflate reaches ~1000:1).
  std::size_t size_hint() const override {
    const std::size_t raw = raw_->size_hint();
    return raw == 0 ? 0 : std::max<std::size_t>(raw * 8, 4096);
  }
  GzipInput(const GzipInput&) = delete;
  GzipInput& operator=(const GzipInput&) = delete;

  long read(char* dst, std::size_t n) override {
    if (!ok_) return -1;
    z_.next_out = reinterpret_cast<Bytef*>(dst);
    z_.avail_out = static_cast<uInt>(n);
    while (z_.avail_out == n && !done_) {
      if (z_.avail_in == 0 && !raw_eof_ && !refill()) return -1;
      const int rc = inflate(&z_, Z_NO_FLUSH);
      if (rc == Z_STREAM_END) {
        // Is another member there?
        if (z_.avail_in == 0 && !raw_eof_ && !refill()) return -1;
        if (z_.avail_in == 0) {
          done_ = true;
        } else {
          inflateReset(&z_);  // another member follows (cat a.gz b.gz)
        }
        continue;
      }
      if (rc == Z_BUF_ERROR && z_.avail_in == 0 && raw_eof_) {
        error_ = "gzip: the compressed data ends early (truncated file)";
        return -1;
      }
      if (rc != Z_OK && rc != Z_BUF_ERROR) {
        error_ = std::string("gzip: ") + (z_.msg != nullptr ? z_.msg : "corrupt data");
        return -1;
      }
    }
    return static_cast<long>(n - z_.avail_out);
  }

 private:
  /// Reads the next compressed block into in_; false (error_ set) on a read error.
  bool refill() {
    const long got = raw_->read(in_.data(), in_.size());
    if (got < 0) {
      error_ = raw_->error();
      return false;
    }
    raw_eof_ = got == 0;
    z_.next_in = reinterpret_cast<Bytef*>(in_.data());
    z_.avail_in = static_cast<uInt>(got);
    return true;
  }
  static std::size_t in_size(std::size_t hint) {
    constexpr std::size_t kMax = std::size_t{1} << 18;
    return hint == 0 || hint > kMax ? kMax : std::max<std::size_t>(hint, 64);
  }
  std::unique_ptr<RawInput> raw_;
  std::vector<char> in_;
  z_stream z_{};
  bool ok_ = false, raw_eof_ = false, done_ = false;
};

/// Bytes already read from a RawInput, served before the rest of it.
class PrefixedInput final : public RawInput {
 public:
  PrefixedInput(std::unique_ptr<RawInput> raw, std::string head)
      : raw_(std::move(raw)), head_(std::move(head)) {}
  std::size_t size_hint() const override { return raw_->size_hint(); }
  long read(char* dst, std::size_t n) override {
    if (pos_ < head_.size()) {
      const std::size_t k = std::min(n, head_.size() - pos_);
      std::memcpy(dst, head_.data() + pos_, k);
      pos_ += k;
      return static_cast<long>(k);
    }
    const long got = raw_->read(dst, n);
    if (got < 0) error_ = raw_->error();
    return got;
  }

 private:
  std::unique_ptr<RawInput> raw_;
  std::string head_;
  std::size_t pos_ = 0;
};

}  // namespace

std::unique_ptr<RawInput> open_fd_input(int fd, bool owned) {
  return std::make_unique<FdInput>(fd, owned);
}
std::unique_ptr<RawInput> open_memory_input(std::string_view data) {
  return std::make_unique<MemoryInput>(data);
}

std::unique_ptr<RawInput> open_maybe_gzip(std::unique_ptr<RawInput> raw) {
  std::string head(2, '\0');
  std::size_t have = 0;
  while (have < head.size()) {
    const long got = raw->read(&head[have], head.size() - have);
    if (got <= 0) break;  // an error shows again on the next read
    have += static_cast<std::size_t>(got);
  }
  head.resize(have);
  if (have == 2 && static_cast<unsigned char>(head[0]) == 0x1FU &&
      static_cast<unsigned char>(head[1]) == 0x8BU) {
    return std::make_unique<GzipInput>(std::move(raw), std::move(head));
  }
  return std::make_unique<PrefixedInput>(std::move(raw), std::move(head));
}

bool BufferedInput::fill(std::size_t want) {
  while (end_ - pos_ < want && !eof_) {
    if (pos_ > 0 && (end_ - pos_ + chunk_ > buf_.size() || pos_ >= chunk_)) {
      std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
      end_ -= pos_;
      consumed_ += pos_;
      pos_ = 0;
    }
    if (buf_.size() - end_ < chunk_ / 2) buf_.resize(end_ + chunk_);
    const long got = in_->read(buf_.data() + end_, buf_.size() - end_);
    if (got < 0) {
      error_ = in_->error();
      return false;
    }
    if (got == 0) eof_ = true;
    end_ += static_cast<std::size_t>(got);
  }
  return end_ - pos_ >= want;
}

void BufferedInput::skip_byte_order_mark() {
  if (mark_checked_) return;
  mark_checked_ = true;
  fill(3);
  if (end_ - pos_ >= 3 && std::memcmp(buf_.data() + pos_, "\xEF\xBB\xBF", 3) == 0) pos_ += 3;
}

std::string_view BufferedInput::peek(std::size_t n) {
  skip_byte_order_mark();
  fill(n);
  return {buf_.data() + pos_, std::min(n, end_ - pos_)};
}

bool BufferedInput::next_line(std::string_view& line) {
  skip_byte_order_mark();
  std::size_t scanned = 0;
  for (;;) {
    const char* start = buf_.data() + pos_;
    const auto* nl =
        static_cast<const char*>(std::memchr(start + scanned, '\n', end_ - pos_ - scanned));
    if (nl != nullptr) {
      std::size_t len = static_cast<std::size_t>(nl - start);
      pos_ += len + 1;
      if (len > 0 && start[len - 1] == '\r') --len;
      line = {start, len};
      return true;
    }
    scanned = end_ - pos_;
    if (eof_ || !error_.empty()) {
      if (scanned == 0) return false;
      line = {start, scanned};
      pos_ = end_;
      return true;
    }
    if (scanned >= kMaxLine) {
      error_ = "longer than 1 MiB (the limit of a log line)";
      line_too_long_ = true;
      return false;
    }
    if (!fill(scanned + 1) && !error_.empty()) return false;
  }
}

bool BufferedInput::take(std::size_t n, const char*& bytes) {
  if (end_ - pos_ < n && !fill(n)) return false;
  bytes = buf_.data() + pos_;
  pos_ += n;
  return true;
}

}  // namespace sftc::sil::detail
