#pragma once
// Vector BLF (binary logging format), as Vector's tools and python-can 4.1 (can/io/blf.py) write
// it:
//   file header  "LOGG", header size (144), application and BLF versions, file size, uncompressed
//                size, object count, start and stop time (Windows SYSTEMTIME, local time, ms)
//   objects      "LOBJ", header size, header version (1: flags, client, object version, u64
//                timestamp; 2: flags, timestamp status, object version, u64 timestamp, original
//                timestamp), object size, object type; then obj_size % 4 padding bytes
//   LOG_CONTAINER (10) holds further objects, zlib-compressed (method 2) or stored (0), in
//                containers of up to 128 KiB; an object may continue in the next container.
// Frames are read from CAN_MESSAGE (1), CAN_MESSAGE2 (86), CAN_FD_MESSAGE (100),
// CAN_FD_MESSAGE_64 (101) and CAN_ERROR_EXT (73); other object types are skipped and counted in
// LogStats::unknown_objects. The time of an object is the file's start time plus its timestamp
// in units of its flags (1: 10 us, 2: 1 ns), as python-can reads it. The channel (1-based) becomes
// LoggedFrame::iface ("1"). A truncated or corrupt file is an error naming the byte offset.
// Reading is through sil/frame_source.hpp (the format is detected by "LOGG").
#include <cstdint>
#include <cstdio>
#include <string>

#include "canlog/candump_log.hpp"

namespace sftc::sil {

/// BLF object types this reader and writer know.
enum BlfObjectType : std::uint32_t {
  kBlfCanMessage = 1,
  kBlfLogContainer = 10,
  kBlfCanErrorExt = 73,
  kBlfCanMessage2 = 86,
  kBlfCanFdMessage = 100,
  kBlfCanFdMessage64 = 101,
};

/// Writes frames as python-can's BLFWriter does: CAN_MESSAGE for classic data and remote frames,
/// CAN_FD_MESSAGE for CAN FD, CAN_ERROR_EXT for error frames, 1 ns timestamps from the first
/// frame's time rounded down to the ms (the start time in the header; 0 when that is before 1990,
/// i.e. not a Unix time), zlib containers of 128 KiB. Channel: an iface that is a number is that
/// channel, one ending in digits N (vcan0) is channel N + 1 (python-can's rule), else 1.
class BlfWriter {
 public:
  /// `out` must stay open until finish(); the header is completed there when out is seekable.
  explicit BlfWriter(std::FILE* out, int compression_level = 6);
  bool write(const LoggedFrame& frame);
  /// Flushes the last container and rewrites the header. false and error() on a write error.
  bool finish();
  const std::string& error() const { return error_; }

 private:
  void add_object(std::uint32_t type, const std::uint8_t* body, std::size_t size,
                  std::uint64_t time_ns);
  bool write_container(std::size_t plain);
  bool write_header();

  std::FILE* out_;
  int level_;
  std::string buffer_;
  std::string compressed_;
  bool started_ = false;
  std::uint64_t start_ns_ = 0, last_ns_ = 0, file_size_ = 0, uncompressed_size_ = 0;
  std::uint32_t objects_ = 0;
  std::string error_;
};

/// The BLF channel of a log interface name (see BlfWriter), also used for ASC channels.
unsigned channel_number(const std::string& iface);

}  // namespace sftc::sil
