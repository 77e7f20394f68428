#include "hal/cortex_m/semihosting.hpp"

#include <cstring>

namespace sftc::hal::cortex_m::semihosting {
namespace {

enum Op : std::uint32_t {
  kSysOpen = 0x01,
  kSysClose = 0x02,
  kSysWrite0 = 0x04,
  kSysRead = 0x06,
  kSysGetCmdline = 0x15,
  kSysExit = 0x18,
};
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr std::uint32_t kAdpStoppedRunTimeErrorUnknown = 0x20023;

std::uint32_t call(std::uint32_t op, const void* arg) {
  std::uint32_t result = 0;
  asm volatile(
      "mov r0, %[op]\n"
      "mov r1, %[arg]\n"
      "bkpt 0xAB\n"
      "mov %[result], r0\n"
      : [result] "=r"(result)
      : [op] "r"(op), [arg] "r"(arg)
      : "r0", "r1", "memory");
  return result;
}

}  // namespace

void write(const char* text) {
  call(kSysWrite0, text);
}

void exit(bool success) {
  // AArch32 SYS_EXIT takes the reason code itself in r1 (not a parameter block).
  const std::uint32_t reason =
      success ? kAdpStoppedApplicationExit : kAdpStoppedRunTimeErrorUnknown;
  call(kSysExit, reinterpret_cast<const void*>(static_cast<std::uintptr_t>(reason)));
  for (;;) {
  }
}

bool command_line(char* buf, std::size_t size) {
  std::uint32_t block[2] = {reinterpret_cast<std::uintptr_t>(buf),
                            static_cast<std::uint32_t>(size)};
  return call(kSysGetCmdline, block) == 0;
}

int open_read(const char* path) {
  constexpr std::uint32_t kModeRb = 1;
  const std::uint32_t block[3] = {reinterpret_cast<std::uintptr_t>(path), kModeRb,
                                  static_cast<std::uint32_t>(std::strlen(path))};
  return static_cast<int>(call(kSysOpen, block));
}

std::size_t read(int handle, void* buf, std::size_t size) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                  reinterpret_cast<std::uintptr_t>(buf),
                                  static_cast<std::uint32_t>(size)};
  const std::uint32_t not_read = call(kSysRead, block);  // bytes NOT read
  return not_read > size ? 0 : size - not_read;
}

void close(int handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  call(kSysClose, block);
}

void Line::put(char c) {
  if (len_ < kCapacity) buf_[len_++] = c;
}

Line& Line::operator<<(const char* s) {
  while (*s != '\0') put(*s++);
  return *this;
}

Line& Line::operator<<(std::uint32_t v) {
  char digits[10];
  std::size_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10U);
    v /= 10U;
  } while (v != 0U);
  while (n > 0) put(digits[--n]);
  return *this;
}

Line& Line::operator<<(std::int32_t v) {
  if (v < 0) {
    put('-');
    return *this << (0U - static_cast<std::uint32_t>(v));
  }
  return *this << static_cast<std::uint32_t>(v);
}

Line& Line::operator<<(float v) {
  // Decimal scientific notation with 9 significant digits, computed in float/integers only
  // (no soft-double on the M4): enough to tell neighbouring floats apart next to the hex bits.
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  if ((bits & 0x7F800000U) == 0x7F800000U)
    return *this << ((bits & 0x007FFFFFU) != 0U ? "nan" : (bits >> 31U) != 0U ? "-inf" : "inf");
  if ((bits >> 31U) != 0U) {
    put('-');
    v = -v;
  }
  if (v == 0.0F) return *this << "0";
  std::int32_t exp10 = 0;
  while (v >= 10.0F) {
    v /= 10.0F;
    ++exp10;
  }
  while (v < 1.0F) {
    v *= 10.0F;
    --exp10;
  }
  const auto mantissa = static_cast<std::uint32_t>(v * 1e8F + 0.5F);
  *this << mantissa / 100000000U;
  put('.');
  char frac[8];
  std::uint32_t rest = mantissa % 100000000U;
  for (int i = 7; i >= 0; --i) {
    frac[i] = static_cast<char>('0' + rest % 10U);
    rest /= 10U;
  }
  for (char c : frac) put(c);
  put('e');
  return *this << exp10;
}

Line& Line::hex(std::uint32_t v) {
  put('0');
  put('x');
  for (int shift = 28; shift >= 0; shift -= 4) {
    put("0123456789abcdef"[(v >> static_cast<std::uint32_t>(shift)) & 0xFU]);
  }
  return *this;
}

void Line::flush() {
  buf_[len_] = '\n';
  buf_[len_ + 1] = '\0';
  write(buf_);
  len_ = 0;
}

}  // namespace sftc::hal::cortex_m::semihosting
