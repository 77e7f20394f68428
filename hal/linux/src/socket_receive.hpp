#pragma once
// Private: recvmsg() (one datagram) or recvmmsg() (a batch) with the kernel's receive timestamp
// (SO_TIMESTAMP) and socket drop counter (SO_RXQ_OVFL), shared by the SocketCAN and UDP ports.
#include <netinet/in.h>
#include <sys/types.h>

#include <cstddef>
#include <cstdint>

namespace sftc::hal::detail {

struct ReceiveMetadata {
  std::uint64_t timestamp_us = 0;  ///< kernel receive time mapped onto CLOCK_MONOTONIC [us]
  bool has_drop_count = false;
  std::uint32_t drop_count = 0;  ///< cumulative frames the kernel dropped on this socket
  bool truncated = false;        ///< the datagram was larger than the buffer
};

/// Turns on SO_TIMESTAMP and SO_RXQ_OVFL; false (errno set) when the kernel refuses.
bool enable_receive_metadata(int fd);

/// recvmsg(MSG_DONTWAIT); returns the byte count or -1 with errno (EAGAIN when nothing queued).
ssize_t receive_with_metadata(int fd, void* buffer, std::size_t capacity, ReceiveMetadata& meta);

/// One datagram of a batch: where it goes, and what came.
struct ReceiveSlot {
  void* buffer = nullptr;
  std::size_t capacity = 0;
  std::size_t size = 0;  ///< bytes received
  ReceiveMetadata meta;
  sockaddr_in* source = nullptr;  ///< where the sender's address goes (IPv4); null: not asked
};
inline constexpr std::size_t kMaxReceiveBatch = 64;

/// recvmmsg(MSG_DONTWAIT) of up to `count` (<= kMaxReceiveBatch) datagrams in one system call;
/// the number received, or -1 with errno (EAGAIN when nothing queued).
int receive_batch_with_metadata(int fd, ReceiveSlot* slots, std::size_t count);

/// Adds the growth of the kernel's cumulative drop counter to total (it wraps at 2^32).
void accumulate_drops(const ReceiveMetadata& meta, std::uint32_t& last_seen, std::uint64_t& total);

}  // namespace sftc::hal::detail
