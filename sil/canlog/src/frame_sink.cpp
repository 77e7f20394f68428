#include "canlog/frame_sink.hpp"

#include <cstdio>
#include <ctime>

#include "canlog/blf_log.hpp"

namespace sftc::sil {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

class FileSink : public FrameSink {
 protected:
  explicit FileSink(std::FILE* out, bool owned) : out_(out), owned_(owned) {
    std::setvbuf(out_, nullptr, _IOFBF, std::size_t{1} << 20);
  }
  ~FileSink() override {
    if (owned_ && out_ != nullptr) std::fclose(out_);
  }
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  bool put(const std::string& line) {
    if (std::fwrite(line.data(), 1, line.size(), out_) != line.size() ||
        std::fputc('\n', out_) == EOF) {
      error_ = "write error";
      return false;
    }
    return true;
  }
  bool close() {
    bool ok = std::fflush(out_) == 0;
    if (owned_) ok = std::fclose(out_) == 0 && ok;
    out_ = nullptr;
    if (!ok) error_ = "write error";
    return ok;
  }
  std::FILE* out_;
  bool owned_;
};

class CandumpSink final : public FileSink {
 public:
  using FileSink::FileSink;
  CandumpSink(std::FILE* out, bool owned) : FileSink(out, owned) {}
  bool write(const LoggedFrame& f) override { return put(format_candump_line(f)); }
  bool finish() override { return close(); }
};

std::string asc_date(std::uint64_t ns) {
  // python-can's "%a %b %d %I:%M:%S.mmm %p %Y", local time; 0 (not a Unix time) as its epoch date
  const auto s = static_cast<std::time_t>(ns / 1000000000ULL);
  std::tm t{};
  localtime_r(&s, &t);
  char head[64], tail[16];
  std::strftime(head, sizeof head, "%a %b %d %I:%M:%S", &t);
  std::strftime(tail, sizeof tail, "%p %Y", &t);
  char out[96];
  std::snprintf(out, sizeof out, "%s.%03u %s", head, static_cast<unsigned>(ns / 1000000ULL % 1000U),
                tail);
  return out;
}

class AscSink final : public FileSink {
 public:
  AscSink(std::FILE* out, bool owned) : FileSink(out, owned) {}
  bool write(const LoggedFrame& f) override {
    if (!started_) {
      started_ = true;
      const std::string date = start_date_.empty() ? asc_date(f.time_ns) : start_date_;
      char t[48];
      std::snprintf(t, sizeof t, "%llu.%06llu",
                    static_cast<unsigned long long>(f.time_ns / 1000000000ULL),
                    static_cast<unsigned long long>(f.time_ns % 1000000000ULL / 1000U));
      // Times are written as in the source log (absolute), so a conversion keeps them.
      if (!put("date " + date) || !put("base hex  timestamps absolute") ||
          !put("internal events logged") || !put("Begin Triggerblock " + date) ||
          !put(std::string(t) + " Start of measurement")) {
        return false;
      }
    }
    return put(format_asc_line(f));
  }
  bool finish() override {
    if (!started_ && (!put("date " + (start_date_.empty() ? asc_date(0) : start_date_)) ||
                      !put("base hex  timestamps absolute")))
      return false;
    return put("End TriggerBlock") && close();
  }
  void set_start_date(const std::string& date) override { start_date_ = date; }

 private:
  bool started_ = false;
  std::string start_date_;
};

class BlfSink final : public FileSink {
 public:
  BlfSink(std::FILE* out, bool owned) : FileSink(out, owned), writer_(out) {}
  bool write(const LoggedFrame& f) override { return writer_.write(f) || fail(); }
  bool finish() override { return (writer_.finish() || fail()) && close(); }

 private:
  bool fail() {
    error_ = writer_.error();
    return false;
  }
  BlfWriter writer_;
};

}  // namespace

std::string format_asc_line(const LoggedFrame& lf) {
  const hal::CanFrame& f = lf.frame;
  char line[400];
  int n = 0;
  const unsigned long long sec = lf.time_ns / 1000000000ULL, frac = lf.time_ns % 1000000000ULL;
  if (lf.time_digits == 9) {
    n = std::snprintf(line, sizeof line, "%llu.%09llu ", sec, frac);
  } else {
    n = std::snprintf(line, sizeof line, "%llu.%06llu ", sec, frac / 1000U);
  }
  const unsigned channel = channel_number(lf.iface);
  const char* dir = lf.direction == Direction::kTx ? "Tx" : "Rx";
  char id[16];
  std::snprintf(id, sizeof id, f.extended ? "%Xx" : "%X", static_cast<unsigned>(f.id));
  std::string data;
  for (std::uint8_t i = 0; i < f.len && !f.rtr; ++i) {
    if (i > 0) data += ' ';
    data += kHex[f.data[i] >> 4U];
    data += kHex[f.data[i] & 0x0FU];
  }
  if (f.error) {
    std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%u  ErrorFrame", channel);
  } else if (f.fd) {
    const unsigned flags = 0x1000U | (f.brs ? 0x2000U : 0U) | (f.esi ? 0x4000U : 0U);
    std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n),
                  "CANFD %3u %-4s %8s  %32s %d %d %x %2u %s %8d %4d %8X %8d %8d %8d %8d %8d",
                  channel, dir, id, "", f.brs ? 1 : 0, f.esi ? 1 : 0, hal::len_to_dlc(f.len),
                  static_cast<unsigned>(f.len), data.c_str(), 0, 0, flags, 0, 0, 0, 0, 0);
  } else {
    std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%u  %-15s %-4s %c %x %s",
                  channel, id, dir, f.rtr ? 'r' : 'd', static_cast<unsigned>(f.len), data.c_str());
  }
  return line;
}

LogFormat format_for_path(const std::string& path) {
  const auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".blf") || ends(".BLF")) return LogFormat::kBlf;
  if (ends(".asc") || ends(".ASC")) return LogFormat::kAsc;
  if (ends(".trc") || ends(".TRC")) return LogFormat::kTrc;
  return LogFormat::kCandump;
}

std::unique_ptr<FrameSink> open_frame_sink(const std::string& path, LogFormat format,
                                           std::string& error) {
  if (format == LogFormat::kTrc) {
    error = path + ": TRC is read-only here (write candump, ASC or BLF)";
    return nullptr;
  }
  const bool to_stdout = path == "-";
  std::FILE* out = to_stdout ? stdout : std::fopen(path.c_str(), "wb");
  if (out == nullptr) {
    error = path + ": cannot write";
    return nullptr;
  }
  switch (format) {
    case LogFormat::kAsc:
      return std::make_unique<AscSink>(out, !to_stdout);
    case LogFormat::kBlf:
      return std::make_unique<BlfSink>(out, !to_stdout);
    default:
      return std::make_unique<CandumpSink>(out, !to_stdout);
  }
}

}  // namespace sftc::sil
