#pragma once
// ARM semihosting (bkpt 0xAB) for the images under qemu: text out, files in, exit status. Direct
// calls only: newlib's stdio would pull in malloc (and this is the whole of the image's "libc
// I/O"). Under qemu -semihosting-config enable=on,target=native the host performs each call; on a
// board without a debugger attached a bkpt faults, so production images do not call these.
#include <cstddef>
#include <cstdint>

namespace sftc::hal::cortex_m::semihosting {

/// Writes a NUL-terminated string to the host console (SYS_WRITE0).
void write(const char* text);
/// Ends the program: success (ADP_Stopped_ApplicationExit, qemu exits 0) or failure (exit 1).
[[noreturn]] void exit(bool success);
/// The command line qemu was given with -semihosting-config arg=... (SYS_GET_CMDLINE), into buf.
bool command_line(char* buf, std::size_t size);
/// Opens a host file for binary reading (SYS_OPEN "rb"); -1 on failure.
int open_read(const char* path);
/// Reads up to size bytes (SYS_READ); returns the bytes read (0 at end of file).
std::size_t read(int handle, void* buf, std::size_t size);
void close(int handle);

/// A fixed-capacity line builder for write() (no printf: no heap, no locale).
class Line {
 public:
  Line& operator<<(const char* s);
  Line& operator<<(std::uint32_t v);
  Line& operator<<(std::int32_t v);
  /// A float as %.9g-like decimal (sign, 9 significant digits, exponent) and exact enough to
  /// tell two floats apart in a failure message.
  Line& operator<<(float v);
  Line& hex(std::uint32_t v);
  /// Writes the line plus '\n' to the console and starts a new one.
  void flush();

 private:
  void put(char c);
  static constexpr std::size_t kCapacity = 240;
  char buf_[kCapacity + 2] = {};
  std::size_t len_ = 0;
};

}  // namespace sftc::hal::cortex_m::semihosting
