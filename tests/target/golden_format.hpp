#pragma once
// The golden-vector file: a host run of a scenario, one record per control period, read back by
// the target tests (through semihosting on the MCUs, stdio on aarch64). Little-endian, packed by
// hand (both the host and every target are little-endian with IEEE-754 binary32 floats).
//   header: "SFTCGV02", u32 records, u32 period_us, u32 record_bytes, u32 seed, u32 law
//           (law: the chassis law the run used, kPaperLaw or kRideLaw; golden_sample.hpp)
//   record: u64 t_us, f32 y[10] (P_fr..P_rl Pa, z m, θ rad, φ rad, ż, θ̇, φ̇), f32 spool_cmd[4] m,
//           f32 pressure_ref[4] Pa, f32 rho_hat[4], u32 flags,
//           u8 valve_cmd[kValveBytes] (VALVE_CMD payload the host EcuApp sent for this step)
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace sftc::golden {

inline constexpr char kMagic[8] = {'S', 'F', 'T', 'C', 'G', 'V', '0', '2'};
inline constexpr std::size_t kValveBytes = 16;

struct Header {
  std::uint32_t records = 0;
  std::uint32_t period_us = 0;
  std::uint32_t record_bytes = 0;
  std::uint32_t seed = 0;
  std::uint32_t law = 0;
};
inline constexpr std::size_t kHeaderBytes = 8 + 5 * 4;
inline constexpr std::uint32_t kPaperLaw = 0;  // the paper's chassis SMC (synchronous-faults)
inline constexpr std::uint32_t kRideLaw = 1;   // the ride law (README "Ride control"), a road

struct Record {
  std::uint64_t t_us = 0;
  std::array<float, 10> y{};
  std::array<float, 4> spool_cmd_m{};
  std::array<float, 4> pressure_ref_pa{};
  std::array<float, 4> rho_hat{};
  std::uint32_t flags = 0;
  std::array<std::uint8_t, kValveBytes> valve_cmd{};
};
inline constexpr std::size_t kRecordBytes = 8 + 4 * (10 + 4 + 4 + 4) + 4 + kValveBytes;

namespace detail {
template <typename T>
inline std::size_t put(std::uint8_t* p, const T& v) {
  std::memcpy(p, &v, sizeof v);
  return sizeof v;
}
template <typename T>
inline std::size_t get(const std::uint8_t* p, T& v) {
  std::memcpy(&v, p, sizeof v);
  return sizeof v;
}
}  // namespace detail

inline void write_header(const Header& h, std::uint8_t (&out)[kHeaderBytes]) {
  std::memcpy(out, kMagic, sizeof kMagic);
  std::size_t n = sizeof kMagic;
  n += detail::put(out + n, h.records);
  n += detail::put(out + n, h.period_us);
  n += detail::put(out + n, h.record_bytes);
  n += detail::put(out + n, h.seed);
  detail::put(out + n, h.law);
}

/// False when the magic, the record size or the law does not match this build.
inline bool read_header(const std::uint8_t (&in)[kHeaderBytes], Header& h) {
  if (std::memcmp(in, kMagic, sizeof kMagic) != 0) return false;
  std::size_t n = sizeof kMagic;
  n += detail::get(in + n, h.records);
  n += detail::get(in + n, h.period_us);
  n += detail::get(in + n, h.record_bytes);
  n += detail::get(in + n, h.seed);
  detail::get(in + n, h.law);
  return h.record_bytes == kRecordBytes && (h.law == kPaperLaw || h.law == kRideLaw);
}

inline void write_record(const Record& r, std::uint8_t (&out)[kRecordBytes]) {
  std::size_t n = detail::put(out, r.t_us);
  for (float v : r.y) n += detail::put(out + n, v);
  for (float v : r.spool_cmd_m) n += detail::put(out + n, v);
  for (float v : r.pressure_ref_pa) n += detail::put(out + n, v);
  for (float v : r.rho_hat) n += detail::put(out + n, v);
  n += detail::put(out + n, r.flags);
  std::memcpy(out + n, r.valve_cmd.data(), kValveBytes);
}

inline void read_record(const std::uint8_t* in, Record& r) {
  std::size_t n = detail::get(in, r.t_us);
  for (float& v : r.y) n += detail::get(in + n, v);
  for (float& v : r.spool_cmd_m) n += detail::get(in + n, v);
  for (float& v : r.pressure_ref_pa) n += detail::get(in + n, v);
  for (float& v : r.rho_hat) n += detail::get(in + n, v);
  n += detail::get(in + n, r.flags);
  std::memcpy(r.valve_cmd.data(), in + n, kValveBytes);
}

}  // namespace sftc::golden
