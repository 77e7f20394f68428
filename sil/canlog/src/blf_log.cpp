#include "canlog/blf_log.hpp"

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <ctime>
#include <memory>
#include <vector>

#include "frame_sources.hpp"

namespace sftc::sil {
namespace {

constexpr std::size_t kFileHeaderMin = 72;  // up to the stop time; files pad it to 144
constexpr std::size_t kFileHeaderSize = 144;
constexpr std::size_t kBaseHeader = 16;
constexpr std::size_t kContainerHeader = 16;
constexpr std::size_t kMaxObject = std::size_t{16} << 20;  // no real object is near this
constexpr std::size_t kContainerData = std::size_t{128} * 1024U;
constexpr std::uint32_t kExtFlag = 0x80000000U;
constexpr std::uint32_t kTimeTenMics = 1U;
constexpr std::uint32_t kTimeOneNans = 2U;
constexpr std::uint64_t kUnixTimeFloor_ns =
    631152000ULL * 1000000000ULL;  // 1990, python-can's rule

std::uint16_t u16(const char* p) {
  std::uint16_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
std::uint32_t u32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
std::uint64_t u64(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
std::uint8_t u8(const char* p) {
  return static_cast<std::uint8_t>(*p);
}

/// SYSTEMTIME (year, month, weekday, day, hour, minute, second, ms) in local time to Unix ns; 0
/// when it is no date (python-can writes zeros for times before 1990).
std::uint64_t systemtime_ns(const char* p) {
  std::tm t{};
  t.tm_year = u16(p) - 1900;
  t.tm_mon = u16(p + 2) - 1;
  t.tm_mday = u16(p + 6);
  t.tm_hour = u16(p + 8);
  t.tm_min = u16(p + 10);
  t.tm_sec = u16(p + 12);
  t.tm_isdst = -1;
  const unsigned ms = u16(p + 14);
  if (u16(p) < 1970 || t.tm_mon < 0 || t.tm_mon > 11 || t.tm_mday < 1 || t.tm_mday > 31 || ms > 999)
    return 0;
  const std::time_t s = std::mktime(&t);
  if (s < 0) return 0;
  return static_cast<std::uint64_t>(s) * 1000000000ULL + ms * 1000000ULL;
}

void put_systemtime(char* p, std::uint64_t ns) {
  std::memset(p, 0, 16);
  if (ns < kUnixTimeFloor_ns) return;
  const auto s = static_cast<std::time_t>(ns / 1000000000ULL);
  std::tm t{};
  localtime_r(&s, &t);
  const std::uint16_t f[8] = {static_cast<std::uint16_t>(t.tm_year + 1900),
                              static_cast<std::uint16_t>(t.tm_mon + 1),
                              static_cast<std::uint16_t>(t.tm_wday),
                              static_cast<std::uint16_t>(t.tm_mday),
                              static_cast<std::uint16_t>(t.tm_hour),
                              static_cast<std::uint16_t>(t.tm_min),
                              static_cast<std::uint16_t>(t.tm_sec),
                              static_cast<std::uint16_t>(ns / 1000000ULL % 1000U)};
  std::memcpy(p, f, sizeof f);
}

enum class Parsed : std::uint8_t { kFrame, kSkipped, kNeedMore, kError };

/// Bytes without the zero-fill of std::vector::resize (each container's 128 KiB is written by
/// inflate right after).
class ByteBuffer {
 public:
  const char* data() const { return p_.get(); }
  std::size_t size() const { return size_; }
  /// n more bytes at the end, uninitialised; returns where they start.
  char* grow(std::size_t n) {
    if (size_ + n > cap_) {
      const std::size_t cap = std::max(size_ + n, 2 * cap_);
      std::unique_ptr<char[]> q(new char[cap]);
      if (size_ > 0) std::memcpy(q.get(), p_.get(), size_);
      p_ = std::move(q);
      cap_ = cap;
    }
    char* at = p_.get() + size_;
    size_ += n;
    return at;
  }
  void erase_front(std::size_t n) {
    if (n < size_) std::memmove(p_.get(), p_.get() + n, size_ - n);
    size_ = n < size_ ? size_ - n : 0;
  }

 private:
  std::unique_ptr<char[]> p_;
  std::size_t size_ = 0, cap_ = 0;
};

class BlfSource final : public FrameSource {
 public:
  BlfSource(std::unique_ptr<detail::BufferedInput> in, std::string name)
      : FrameSource(std::move(name), LogFormat::kBlf), in_(std::move(in)) {}

  std::uint64_t offset() const override { return in_->offset(); }

  bool next(LoggedFrame& out) override {
    if (!error_.empty()) return false;
    if (!started_ && !read_file_header()) return false;
    for (;;) {
      std::size_t used = 0;
      const Parsed p = parse_object(inner_.data() + inner_pos_, inner_.size() - inner_pos_,
                                    inner_base_ + inner_pos_, true, out, used);
      if (p == Parsed::kError) return false;
      if (p != Parsed::kNeedMore) {
        inner_pos_ += used;
        if (p == Parsed::kFrame) return true;
        continue;
      }
      const int top = read_top_object(out);
      if (top == 1) return true;
      if (top < 0) return false;
      if (top == 0) {  // the end of the file
        if (inner_pos_ < inner_.size() &&
            !all_zero(inner_.data() + inner_pos_, inner_.size() - inner_pos_)) {
          // fail_at, not fail_top: this function returns bool (fail_top's -1 would read as true)
          return fail_at(container_offset_,
                         "the last container ends inside an object (truncated file)");
        }
        return false;
      }
    }
  }

 private:
  bool fail_at(std::uint64_t offset, const std::string& what) {
    error_ = name_ + ": byte " + std::to_string(offset) + ": " + what;
    return false;
  }
  int fail_top(std::uint64_t offset, const std::string& what) {
    fail_at(offset, what);
    return -1;
  }
  static bool all_zero(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (p[i] != 0) return false;
    }
    return true;
  }

  bool read_file_header() {
    started_ = true;
    const char* h = nullptr;
    if (!in_->take(kFileHeaderMin, h)) {
      return fail_at(0, in_->error().empty() ? "file header of " + std::to_string(in_->got()) +
                                                   " bytes, a BLF header has 144 (truncated file)"
                                             : in_->error());
    }
    if (std::memcmp(h, "LOGG", 4) != 0) return fail_at(0, "no BLF signature 'LOGG'");
    const std::uint32_t size = u32(h + 4);
    if (size < kFileHeaderMin || size > 4096) {
      return fail_at(4, "file header size " + std::to_string(size) + " is not 72..4096");
    }
    start_ns_ = systemtime_ns(h + 40);
    const char* rest = nullptr;
    if (size > kFileHeaderMin && !in_->take(size - kFileHeaderMin, rest)) {
      return fail_at(kFileHeaderMin, "file header ends early (truncated file)");
    }
    return true;
  }

  /// 1 a frame (a top-level CAN object), 2 a container was read or an object skipped, 0 the
  /// end of the file, -1 an error.
  int read_top_object(LoggedFrame& out) {
    const std::uint64_t at = in_->offset();
    const char* b = nullptr;
    if (!in_->take(kBaseHeader, b)) {
      if (!in_->error().empty()) return fail_top(at, in_->error());
      if (in_->got() == 0 || all_zero_tail()) return 0;
      return fail_top(at, "object header of " + std::to_string(in_->got()) +
                              " bytes, 16 expected (truncated file)");
    }
    if (std::memcmp(b, "LOBJ", 4) != 0) return fail_top(at, "no object signature 'LOBJ'");
    const std::uint16_t header_size = u16(b + 4);
    const std::uint32_t size = u32(b + 8);
    const std::uint32_t type = u32(b + 12);
    if (size < kBaseHeader || header_size < kBaseHeader || header_size > size ||
        size > kMaxObject) {
      return fail_top(at, "object of type " + std::to_string(type) + " has size " +
                              std::to_string(size) + " and header size " +
                              std::to_string(header_size));
    }
    const char* body = nullptr;
    if (!in_->take(size - kBaseHeader, body)) {
      return fail_top(at, "object of type " + std::to_string(type) + " and " +
                              std::to_string(size) + " bytes ends after " +
                              std::to_string(kBaseHeader + in_->got()) + " (truncated file)");
    }
    if (type != kBlfLogContainer) {
      // Older writers put objects at the top level: the same objects as inside a container.
      std::vector<char> whole(b, b + kBaseHeader);
      whole.insert(whole.end(), body, body + (size - kBaseHeader));
      std::size_t used = 0;
      const Parsed p = parse_object(whole.data(), whole.size(), at, false, out, used);
      skip_padding(size);
      if (p == Parsed::kError) return -1;
      return p == Parsed::kFrame ? 1 : 2;
    }
    const char* c = body + (header_size - kBaseHeader);
    const std::size_t payload = size - header_size;
    if (payload < kContainerHeader)
      return fail_top(at, "log container of " + std::to_string(size) + " bytes");
    const std::uint16_t method = u16(c);
    const std::uint32_t plain = u32(c + 8);
    const char* data = c + kContainerHeader;
    const std::size_t data_size = payload - kContainerHeader;
    container_offset_ = at;
    // Keep the unparsed tail (an object continuing here), then append this container's data.
    inner_base_ += inner_pos_;
    inner_.erase_front(inner_pos_);
    inner_pos_ = 0;
    if (method == 0) {
      if (data_size > 0) std::memcpy(inner_.grow(data_size), data, data_size);  // grow(0): null
    } else if (method == 2) {
      if (plain > kMaxObject) {
        return fail_top(at,
                        "log container claims " + std::to_string(plain) + " uncompressed bytes");
      }
      const std::string what = inflate_container(data, data_size, inner_.grow(plain), plain);
      if (!what.empty()) {
        return fail_top(at, "log container does not inflate to its " + std::to_string(plain) +
                                " bytes (zlib: " + what + ")");
      }
    } else {
      return fail_top(at, "log container compression method " + std::to_string(method) +
                              " (known: 0 none, 2 zlib)");
    }
    skip_padding(size);
    return 2;
  }

  /// A container's zlib stream into exactly `plain` bytes at dst, with libdeflate (whole-buffer
  /// decompression, 2-3x zlib's inflate; the zlib header and the adler32 trailer are checked), and
  /// the data must fill the container's declared uncompressed size exactly.
  std::string inflate_container(const char* data, std::size_t size, char* dst, std::size_t plain) {
    if (inflater_ == nullptr) inflater_ = libdeflate_alloc_decompressor();
    if (inflater_ == nullptr) return "cannot allocate the decompressor";
    std::size_t produced = 0;
    const libdeflate_result rc =
        libdeflate_zlib_decompress(inflater_, data, size, dst, plain, &produced);
    if (rc == LIBDEFLATE_INSUFFICIENT_SPACE) return "more data than the size";
    if (rc != LIBDEFLATE_SUCCESS) return "corrupt zlib stream (bad header, data or checksum)";
    return produced == plain ? std::string() : "size differs";
  }

 public:
  ~BlfSource() override {
    if (inflater_ != nullptr) libdeflate_free_decompressor(inflater_);
  }
  BlfSource(const BlfSource&) = delete;
  BlfSource& operator=(const BlfSource&) = delete;

 private:
  bool all_zero_tail() {
    const char* p = nullptr;
    const std::size_t n = in_->got();
    return n < 4 && in_->take(n, p) && all_zero(p, n);
  }

  void skip_padding(std::uint32_t size) {
    const char* p = nullptr;
    const std::size_t pad = size % 4U;
    if (pad != 0 && !in_->take(pad, p)) in_->take(in_->got(), p);  // a file may end without it
  }

  /// One object at p (avail bytes). `stream` true: inside the containers' data, where an object
  /// may be cut (kNeedMore); `at` is its offset for messages (file offset at the top level, else
  /// offset in the containers' uncompressed data).
  Parsed parse_object(const char* p, std::size_t avail, std::uint64_t at, bool stream,
                      LoggedFrame& out, std::size_t& used) {
    const auto where = [&] {
      return stream ? "object at byte " + std::to_string(at) +
                          " of the containers' data (container at file byte " +
                          std::to_string(container_offset_) + ")"
                    : "object at byte " + std::to_string(at);
    };
    const auto bad = [&](const std::string& what) {
      error_ = name_ + ": " + where() + ": " + what;
      return Parsed::kError;
    };
    if (avail < kBaseHeader) return Parsed::kNeedMore;
    std::size_t skip = 0;  // python-can's reader looks up to 8 bytes ahead for the signature
    constexpr std::uint32_t kLobj = 0x4A424F4CU;  // "LOBJ" little-endian
    while (skip < 8 && skip + 4 <= avail && u32(p + skip) != kLobj) ++skip;
    if (skip + kBaseHeader > avail) return Parsed::kNeedMore;
    if (u32(p + skip) != kLobj) return bad("no object signature 'LOBJ'");
    p += skip;
    at += skip;
    const std::uint16_t header_size = u16(p + 4);
    const std::uint16_t version = u16(p + 6);
    const std::uint32_t size = u32(p + 8);
    const std::uint32_t type = u32(p + 12);
    if (size < header_size || header_size < kBaseHeader || size > kMaxObject) {
      return bad("type " + std::to_string(type) + ": size " + std::to_string(size) +
                 ", header size " + std::to_string(header_size));
    }
    const std::size_t padded = size + size % 4U;
    if (avail - skip < size) return Parsed::kNeedMore;
    used = skip + std::min<std::size_t>(padded, avail - skip);
    if (stream && avail - skip < padded) {
      used = skip + size;  // the padding follows in the next container; the signature scan skips it
    }
    if (type == kBlfLogContainer) return bad("a log container inside a log container");
    if (type != kBlfCanMessage && type != kBlfCanMessage2 && type != kBlfCanFdMessage &&
        type != kBlfCanFdMessage64 && type != kBlfCanErrorExt) {
      ++stats_.unknown_objects;
      return Parsed::kSkipped;
    }
    if (version != 1 && version != 2)
      return bad("object header version " + std::to_string(version) + " (known: 1, 2)");
    if (header_size < kBaseHeader + 16)
      return bad("header size " + std::to_string(header_size) + " below 32");
    const std::uint32_t flags = u32(p + 16);
    const std::uint64_t stamp = u64(p + 24);
    const char* d = p + header_size;
    const std::size_t n = size - header_size;
    // Field by field rather than out = LoggedFrame{}: iface keeps its buffer (no temporary string
    // per frame).
    out.direction = Direction::kNone;
    out.frame = hal::CanFrame{};
    out.raw_dlc = 0;
    // The largest time a text log can say (candump's and ASC's seconds have at most 11 digits).
    constexpr std::uint64_t kMaxTime_ns = 18446744072ULL * 1000000000ULL + 999999999ULL;
    const std::uint64_t unit = flags == kTimeTenMics ? 10000U : 1U;
    if (stamp > kMaxTime_ns / unit || stamp * unit > kMaxTime_ns - start_ns_)
      return bad("timestamp " + std::to_string(stamp) + " is beyond year 2554 (not a time)");
    out.time_ns = start_ns_ + stamp * unit;
    out.time_digits = flags == kTimeTenMics ? 6 : 9;
    hal::CanFrame& f = out.frame;
    const auto need = [&](std::size_t bytes) { return n >= bytes; };
    const auto set_id = [&](std::uint32_t raw) {
      f.extended = (raw & kExtFlag) != 0U;
      f.id = raw & hal::kMaxExtendedId;
      if (!f.extended && f.id > hal::kMaxStandardId) f.extended = true;  // as python-can reads it
    };
    unsigned channel = 0;
    switch (type) {
      case kBlfCanMessage:
      case kBlfCanMessage2: {
        if (!need(16)) return bad("CAN_MESSAGE of " + std::to_string(n) + " bytes, 16 expected");
        channel = u16(d);
        const std::uint8_t fl = u8(d + 2), dlc = u8(d + 3) & 0x0FU;
        set_id(u32(d + 4));
        out.direction = (fl & 0x01U) != 0U ? Direction::kTx : Direction::kRx;
        f.rtr = (fl & 0x80U) != 0U;
        f.len = dlc > 8U ? 8U : dlc;
        if (dlc > 8U) out.raw_dlc = dlc;
        if (!f.rtr) std::memcpy(f.data.data(), d + 8, f.len);
        break;
      }
      case kBlfCanFdMessage: {
        if (!need(20))
          return bad("CAN_FD_MESSAGE of " + std::to_string(n) + " bytes, at least 20 expected");
        channel = u16(d);
        const std::uint8_t fl = u8(d + 2), dlc = u8(d + 3) & 0x0FU, fd_flags = u8(d + 13),
                           valid = u8(d + 14);
        set_id(u32(d + 4));
        out.direction = (fl & 0x01U) != 0U ? Direction::kTx : Direction::kRx;
        f.fd = (fd_flags & 0x01U) != 0U;
        if (f.fd) {
          f.brs = (fd_flags & 0x02U) != 0U;
          f.esi = (fd_flags & 0x04U) != 0U;
        } else {
          f.rtr = (fl & 0x80U) != 0U;
        }
        if (!fill_data(f, out, dlc, valid, d + 20, n - 20)) return bad(error_detail_);
        break;
      }
      case kBlfCanFdMessage64: {
        if (!need(40))
          return bad("CAN_FD_MESSAGE_64 of " + std::to_string(n) + " bytes, at least 40 expected");
        channel = u8(d);
        const std::uint8_t dlc = u8(d + 1) & 0x0FU, valid = u8(d + 2);
        set_id(u32(d + 4));
        const std::uint32_t fd_flags = u32(d + 12);
        out.direction = u8(d + 34) != 0U ? Direction::kTx : Direction::kRx;
        f.fd = (fd_flags & 0x1000U) != 0U;
        if (f.fd) {
          f.brs = (fd_flags & 0x2000U) != 0U;
          f.esi = (fd_flags & 0x4000U) != 0U;
        } else {
          f.rtr = (fd_flags & 0x0010U) != 0U;
        }
        if (!fill_data(f, out, dlc, valid, d + 40, n - 40)) return bad(error_detail_);
        break;
      }
      default: {  // kBlfCanErrorExt
        if (!need(24))
          return bad("CAN_ERROR_EXT of " + std::to_string(n) + " bytes, at least 24 expected");
        channel = u16(d);
        const std::uint8_t dlc = u8(d + 10) & 0x0FU;
        f.error = true;
        f.extended = true;
        f.id = u32(d + 16) & hal::kMaxExtendedId;
        if (f.id == 0)
          f.id = 0x80U;  // no class given (python-can writes 0): CAN_ERR_BUSERROR, as ASC
        f.len = dlc > 8U ? 8U : dlc;
        if (n >= 24U + f.len) std::memcpy(f.data.data(), d + 24, f.len);
        break;
      }
    }
    char digits[8];
    std::size_t n_digits = 0;
    do {  // the channel in decimal, without a std::string temporary
      digits[n_digits++] = static_cast<char>('0' + channel % 10U);
      channel /= 10U;
    } while (channel != 0U);
    out.iface.resize(n_digits);
    for (std::size_t i = 0; i < n_digits; ++i) out.iface[i] = digits[n_digits - 1 - i];
    f.timestamp_us = out.time_us();
    return Parsed::kFrame;
  }

  bool fill_data(hal::CanFrame& f, LoggedFrame& out, std::uint8_t dlc, std::uint8_t valid,
                 const char* data, std::size_t avail) {
    if (f.rtr) {
      f.len = dlc > 8U ? 8U : dlc;
      return true;
    }
    std::uint8_t len = valid;
    if (f.fd) {
      if (len > hal::kMaxFdLen || !hal::frame_len_is_valid(len, true)) {
        error_detail_ = std::to_string(len) + " data bytes is not a CAN FD length";
        return false;
      }
    } else {
      if (len > 8U) len = 8U;
      if (dlc > 8U) out.raw_dlc = dlc;
    }
    if (avail < len) {
      error_detail_ =
          std::to_string(len) + " data bytes, the object holds " + std::to_string(avail);
      return false;
    }
    f.len = len;
    std::memcpy(f.data.data(), data, len);
    return true;
  }

  std::unique_ptr<detail::BufferedInput> in_;
  bool started_ = false;
  std::uint64_t start_ns_ = 0;
  ByteBuffer inner_;  ///< containers' uncompressed data not yet parsed (from inner_pos_)
  std::size_t inner_pos_ = 0;
  std::uint64_t inner_base_ = 0;  ///< offset of inner_[0] in all containers' data
  std::uint64_t container_offset_ = 0;
  std::string error_detail_;
  libdeflate_decompressor* inflater_ = nullptr;  ///< reused for every container
};

std::size_t put_u16(std::uint8_t* p, std::uint16_t v) {
  std::memcpy(p, &v, sizeof v);
  return sizeof v;
}
std::size_t put_u32(std::uint8_t* p, std::uint32_t v) {
  std::memcpy(p, &v, sizeof v);
  return sizeof v;
}

}  // namespace

namespace detail {
std::unique_ptr<FrameSource> make_blf_source(std::unique_ptr<BufferedInput> in, std::string name) {
  return std::make_unique<BlfSource>(std::move(in), std::move(name));
}
}  // namespace detail

unsigned channel_number(const std::string& iface) {
  std::size_t digits = iface.size();
  while (digits > 0 && iface[digits - 1] >= '0' && iface[digits - 1] <= '9') --digits;
  if (digits == iface.size() || iface.size() - digits > 4) return 1;
  const unsigned n = static_cast<unsigned>(std::stoul(iface.substr(digits)));
  return digits == 0 ? (n == 0 ? 1 : n) : n + 1;
}

BlfWriter::BlfWriter(std::FILE* out, int compression_level) : out_(out), level_(compression_level) {
  buffer_.reserve(kContainerData + 512);
}

bool BlfWriter::write_header() {
  char h[kFileHeaderSize] = {};
  std::memcpy(h, "LOGG", 4);  // NOLINT(bugprone-not-null-terminated-result): a 4-byte tag
  const std::uint8_t versions[8] = {5, 0, 0, 0,
                                    2, 6, 8, 1};  // application 5 as python-can, BLF 2.6.8.1
  std::memcpy(h + 4, "\x90\x00\x00\x00", 4);      // NOLINT(bugprone-not-null-terminated-result)
  std::memcpy(h + 8, versions, sizeof versions);
  std::memcpy(h + 16, &file_size_, 8);
  const std::uint64_t plain = uncompressed_size_ + kFileHeaderSize;
  std::memcpy(h + 24, &plain, 8);
  std::memcpy(h + 32, &objects_, 4);
  put_systemtime(h + 40, start_ns_);
  put_systemtime(h + 56, last_ns_);
  if (std::fwrite(h, 1, sizeof h, out_) != sizeof h) {
    error_ = "write error";
    return false;
  }
  return true;
}

void BlfWriter::add_object(std::uint32_t type, const std::uint8_t* body, std::size_t size,
                           std::uint64_t time_ns) {
  std::uint8_t h[32] = {};
  std::memcpy(h, "LOBJ", 4);  // NOLINT(bugprone-not-null-terminated-result): a 4-byte tag
  put_u16(h + 4, 32);
  put_u16(h + 6, 1);
  put_u32(h + 8, static_cast<std::uint32_t>(32 + size));
  put_u32(h + 12, type);
  put_u32(h + 16, kTimeOneNans);
  const std::uint64_t stamp = time_ns > start_ns_ ? time_ns - start_ns_ : 0;
  std::memcpy(h + 24, &stamp, 8);
  buffer_.append(reinterpret_cast<const char*>(h), sizeof h);
  buffer_.append(reinterpret_cast<const char*>(body), size);
  buffer_.append((32 + size) % 4U, '\0');
  ++objects_;
  last_ns_ = time_ns;
}

bool BlfWriter::write(const LoggedFrame& lf) {
  if (!started_) {
    started_ = true;
    start_ns_ = lf.time_ns < kUnixTimeFloor_ns ? 0 : lf.time_ns / 1000000ULL * 1000000ULL;
    if (!write_header()) return false;
    file_size_ = kFileHeaderSize;
  }
  const hal::CanFrame& f = lf.frame;
  const auto channel = static_cast<std::uint16_t>(channel_number(lf.iface));
  const std::uint32_t id = f.id | (f.extended && !f.error ? kExtFlag : 0U);
  const std::uint8_t dir = lf.direction == Direction::kTx ? 0x01U : 0x00U;
  std::uint8_t b[84] = {};
  if (f.error) {
    put_u16(b, channel);
    b[10] = f.len;
    put_u32(b + 16, f.id);
    std::memcpy(b + 24, f.data.data(), std::min<std::size_t>(f.len, 8));
    add_object(kBlfCanErrorExt, b, 32, lf.time_ns);
  } else if (f.fd) {
    put_u16(b, channel);
    b[2] = dir;
    b[3] = hal::len_to_dlc(f.len);
    put_u32(b + 4, id);
    b[13] = static_cast<std::uint8_t>(0x01U | (f.brs ? 0x02U : 0U) | (f.esi ? 0x04U : 0U));
    b[14] = f.len;
    std::memcpy(b + 20, f.data.data(), f.len);
    add_object(kBlfCanFdMessage, b, 84, lf.time_ns);
  } else {
    put_u16(b, channel);
    b[2] = static_cast<std::uint8_t>(dir | (f.rtr ? 0x80U : 0U));
    b[3] = lf.raw_dlc > 8U && f.len == 8U ? lf.raw_dlc : f.len;
    put_u32(b + 4, id);
    if (!f.rtr) std::memcpy(b + 8, f.data.data(), std::min<std::size_t>(f.len, 8));
    add_object(kBlfCanMessage, b, 16, lf.time_ns);
  }
  return buffer_.size() < kContainerData || write_container(kContainerData);
}

bool BlfWriter::write_container(std::size_t plain) {
  uLongf bound = compressBound(static_cast<uLong>(plain));
  compressed_.resize(bound);
  if (compress2(reinterpret_cast<Bytef*>(&compressed_[0]), &bound,
                reinterpret_cast<const Bytef*>(buffer_.data()), static_cast<uLong>(plain),
                level_) != Z_OK) {
    error_ = "zlib compression failed";
    return false;
  }
  std::uint8_t h[32] = {};
  std::memcpy(h, "LOBJ", 4);  // NOLINT(bugprone-not-null-terminated-result): a 4-byte tag
  put_u16(h + 4, 16);
  put_u16(h + 6, 1);
  const auto size = static_cast<std::uint32_t>(32 + bound);
  put_u32(h + 8, size);
  put_u32(h + 12, kBlfLogContainer);
  put_u16(h + 16, 2);  // zlib
  put_u32(h + 24, static_cast<std::uint32_t>(plain));
  const char pad[4] = {};
  if (std::fwrite(h, 1, sizeof h, out_) != sizeof h ||
      std::fwrite(compressed_.data(), 1, bound, out_) != bound ||
      std::fwrite(pad, 1, size % 4U, out_) != size % 4U) {
    error_ = "write error";
    return false;
  }
  file_size_ += size + size % 4U;
  uncompressed_size_ += 32 + plain;
  buffer_.erase(0, plain);  // an object may continue in the next container, as python-can splits
  return true;
}

bool BlfWriter::finish() {
  if (!started_) {
    started_ = true;
    if (!write_header()) return false;
    file_size_ = kFileHeaderSize;
  }
  if (!buffer_.empty() && !write_container(buffer_.size())) return false;
  if (std::fflush(out_) != 0) {
    error_ = "write error";
    return false;
  }
  if (std::fseek(out_, 0, SEEK_SET) == 0) {  // not on a pipe: the header keeps its first form
    if (!write_header()) return false;
    std::fseek(out_, 0, SEEK_END);
  }
  if (std::fflush(out_) != 0) {
    error_ = "write error";
    return false;
  }
  return true;
}

}  // namespace sftc::sil
