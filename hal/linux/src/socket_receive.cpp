#include "socket_receive.hpp"

#include <sys/socket.h>
#include <sys/time.h>

#include <array>
#include <cstring>

#include "hal/linux/realtime.hpp"

namespace sftc::hal::detail {

bool enable_receive_metadata(int fd) {
  const int on = 1;
  return setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) == 0 &&
         setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) == 0;
}

namespace {

// SO_TIMESTAMP is wall-clock time; the HAL's time base is CLOCK_MONOTONIC. Shift by the current
// offset between the two (the age of the frame is what matters, and that survives the shift).
std::uint64_t realtime_to_monotonic_us(const timeval& stamp) {
  const std::uint64_t stamp_ns = static_cast<std::uint64_t>(stamp.tv_sec) * 1000000000ULL +
                                 static_cast<std::uint64_t>(stamp.tv_usec) * 1000ULL;
  const std::uint64_t real_now = rt::clock_ns(CLOCK_REALTIME);
  const std::uint64_t mono_now = rt::clock_ns(CLOCK_MONOTONIC);
  const std::uint64_t age_ns = real_now > stamp_ns ? real_now - stamp_ns : 0;
  return (mono_now > age_ns ? mono_now - age_ns : 0) / 1000ULL;
}

}  // namespace

namespace {

using Control = char[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];

ReceiveMetadata parse_metadata(msghdr& msg) {
  ReceiveMetadata meta;
  meta.truncated = (msg.msg_flags & MSG_TRUNC) != 0;
  bool stamped = false;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMP) {
      timeval stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof(stamp));
      meta.timestamp_us = realtime_to_monotonic_us(stamp);
      stamped = true;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&meta.drop_count, CMSG_DATA(c), sizeof(meta.drop_count));
      meta.has_drop_count = true;
    }
  }
  if (!stamped) meta.timestamp_us = rt::clock_ns(CLOCK_MONOTONIC) / 1000ULL;
  return meta;
}

}  // namespace

ssize_t receive_with_metadata(int fd, void* buffer, std::size_t capacity, ReceiveMetadata& meta) {
  iovec iov{buffer, capacity};
  alignas(cmsghdr) Control control;
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  const ssize_t size = recvmsg(fd, &msg, MSG_DONTWAIT);
  if (size < 0) return size;
  meta = parse_metadata(msg);
  return size;
}

int receive_batch_with_metadata(int fd, ReceiveSlot* slots, std::size_t count) {
  if (count > kMaxReceiveBatch) count = kMaxReceiveBatch;
  std::array<iovec, kMaxReceiveBatch> iov{};
  std::array<mmsghdr, kMaxReceiveBatch> msgs{};
  alignas(cmsghdr) Control control[kMaxReceiveBatch];
  for (std::size_t i = 0; i < count; ++i) {
    iov[i] = iovec{slots[i].buffer, slots[i].capacity};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = sizeof(control[i]);
    msgs[i].msg_hdr.msg_name = slots[i].source;
    msgs[i].msg_hdr.msg_namelen = slots[i].source != nullptr ? sizeof(sockaddr_in) : 0;
  }
  const int n = recvmmsg(fd, msgs.data(), static_cast<unsigned>(count), MSG_DONTWAIT, nullptr);
  for (int i = 0; i < n; ++i) {
    slots[i].size = msgs[static_cast<std::size_t>(i)].msg_len;
    slots[i].meta = parse_metadata(msgs[static_cast<std::size_t>(i)].msg_hdr);
  }
  return n;
}

void accumulate_drops(const ReceiveMetadata& meta, std::uint32_t& last_seen, std::uint64_t& total) {
  if (!meta.has_drop_count) return;
  total += static_cast<std::uint32_t>(meta.drop_count - last_seen);
  last_seen = meta.drop_count;
}

}  // namespace sftc::hal::detail
