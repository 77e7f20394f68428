#include "hal/linux/udp_can_port.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "hal/linux/realtime.hpp"
#include "hal/linux/udp_can_datagram.hpp"
#include "socket_receive.hpp"

namespace sftc::hal {
namespace {

/// How far a burst's send time may lie past its receive time and still stamp its frames: the
/// receive time's error (a wall-clock adjustment), not another clock's offset.
constexpr std::uint64_t kSendTimeSlack_us = 1000000;

sockaddr_in loopback_endpoint(std::uint32_t address, std::uint16_t port) {
  sockaddr_in endpoint{};
  endpoint.sin_family = AF_INET;
  endpoint.sin_addr.s_addr = address;
  endpoint.sin_port = htons(port);
  return endpoint;
}

bool is_loopback(std::uint32_t address_network_order) {
  return (ntohl(address_network_order) >> 24) == 127U;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// One line of /proc/net/udp ("  sl: AAAAAAAA:PPPP ..."): its local address (as the kernel's
/// u32, i.e. network byte order read as a host integer) and port; false for the header.
bool parse_udp_line(const char* line, std::size_t size, std::uint32_t& address,
                    std::uint16_t& port) {
  std::size_t i = 0;
  while (i < size && line[i] != ':') ++i;  // past "sl:"
  ++i;
  while (i < size && line[i] == ' ') ++i;
  std::uint32_t a = 0;
  std::uint32_t p = 0;
  int digits = 0;
  for (; i < size && line[i] != ':'; ++i, ++digits) {
    const int d = hex_digit(line[i]);
    if (d < 0) return false;
    a = (a << 4U) | static_cast<std::uint32_t>(d);
  }
  if (digits != 8 || i >= size) return false;
  digits = 0;
  for (++i; i < size && line[i] != ' '; ++i, ++digits) {
    const int d = hex_digit(line[i]);
    if (d < 0) return false;
    p = (p << 4U) | static_cast<std::uint32_t>(d);
  }
  if (digits != 4) return false;
  address = a;
  port = static_cast<std::uint16_t>(p);
  return true;
}

}  // namespace

bool udp_bound_ports(std::uint32_t address, std::uint16_t base_port, std::uint16_t count,
                     std::uint32_t& mask) {
  const int fd = ::open("/proc/net/udp", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  // The kernel prints the address's u32 as is: on this (little-endian) host that is the
  // network-order value read as an integer, which is how sockaddr_in holds it.
  std::uint32_t found = 0;
  std::array<char, 4096> buffer{};
  std::size_t held = 0;
  bool ok = true;
  for (;;) {
    const ssize_t n = read(fd, buffer.data() + held, buffer.size() - held);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    held += static_cast<std::size_t>(n);
    std::size_t start = 0;
    for (std::size_t i = 0; i < held; ++i) {
      if (buffer[i] != '\n') continue;
      std::uint32_t a = 0;
      std::uint16_t p = 0;
      if (parse_udp_line(buffer.data() + start, i - start, a, p) && (a == address || a == 0U) &&
          p >= base_port && p - base_port < count)
        found |= 1U << static_cast<unsigned>(p - base_port);
      start = i + 1;
    }
    if (n == 0) break;
    if (start == 0 && held == buffer.size()) {  // a line longer than the buffer: not the format
      ok = false;
      break;
    }
    std::memmove(buffer.data(), buffer.data() + start, held - start);
    held -= start;
  }
  close(fd);
  if (ok) mask = found;
  return ok;
}

UdpCanPort::~UdpCanPort() {
  if (fd_ >= 0) close(fd_);
}

ErrorCode UdpCanPort::open(const Config& config, std::string& error) {
  if (fd_ >= 0) {
    error = "udp: port already open";
    return ErrorCode::kInvalidArgument;
  }
  in_addr parsed{};
  if (inet_pton(AF_INET, config.address.c_str(), &parsed) != 1) {
    error = "udp: '" + config.address + "' is not an IPv4 address";
    return ErrorCode::kInvalidArgument;
  }
  if (!is_loopback(parsed.s_addr)) {
    error = "udp: refusing non-loopback address " + config.address +
            " (the CAN-over-loopback transport only uses 127.0.0.0/8)";
    return ErrorCode::kInvalidArgument;
  }
  const std::uint32_t last_port =
      static_cast<std::uint32_t>(config.base_port) + config.endpoint_count - 1U;
  if (config.base_port == 0 || config.endpoint_count < 2 ||
      config.endpoint_count > kMaxEndpointCount || last_port > 65535U) {
    error = "udp: port range [" + std::to_string(config.base_port) + ", " +
            std::to_string(last_port + 1U) + ") must lie within 1..65535 and hold >= 2 ports";
    return ErrorCode::kInvalidArgument;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("udp: socket: ") + std::strerror(errno);
    return ErrorCode::kIoError;
  }
  if (!detail::enable_receive_metadata(fd)) {
    error = std::string("udp: SO_TIMESTAMP/SO_RXQ_OVFL: ") + std::strerror(errno);
    close(fd);
    return ErrorCode::kIoError;
  }
  for (std::uint32_t port = config.base_port; port <= last_port; ++port) {
    const sockaddr_in local = loopback_endpoint(parsed.s_addr, static_cast<std::uint16_t>(port));
    if (bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) == 0) {
      fd_ = fd;
      address_ = parsed.s_addr;
      base_port_ = config.base_port;
      endpoint_count_ = config.endpoint_count;
      bound_port_ = static_cast<std::uint16_t>(port);
      receive_own_ = config.receive_own_messages;
      bound_ports_only_ = config.bound_ports_only;
      stamp_send_time_ = config.stamp_send_time;
      session_ = config.session;
      return ErrorCode::kOk;
    }
    if (errno != EADDRINUSE) {
      error =
          "udp: bind " + config.address + ":" + std::to_string(port) + ": " + std::strerror(errno);
      close(fd);
      return ErrorCode::kIoError;
    }
  }
  close(fd);
  error = "udp: all " + std::to_string(config.endpoint_count) + " ports from " +
          std::to_string(config.base_port) + " are taken (bus full)";
  return ErrorCode::kInvalidArgument;
}

ErrorCode UdpCanPort::send(const CanFrame& frame) {
  return send_all(&frame, 1);
}

ErrorCode UdpCanPort::send_all(const CanFrame* frames, std::size_t count) {
  if (fd_ < 0) return ErrorCode::kNotOpen;
  std::size_t done = 0;
  ErrorCode first = ErrorCode::kOk;
  while (done < count) {  // kMaxBatchFrames frames per system call
    const std::size_t n = count - done < kMaxBatchFrames ? count - done : kMaxBatchFrames;
    const ErrorCode e = send_batch(frames + done, n);
    if (first == ErrorCode::kOk) first = e;
    done += n;
  }
  return first;
}

ErrorCode UdpCanPort::send_batch(const CanFrame* frames, std::size_t count) {
  // One sendmmsg for every frame to every peer: the fan-out costs one system call, not one per
  // peer and frame.
  // The datagrams live until the sendmmsg below (the messages point into them); a session bus
  // fills only the burst, a plain one only the datagrams, so neither is cleared first.
  std::array<std::array<std::uint8_t, kUdpCanMaxDatagramBytes>, kMaxBatchFrames> datagrams;
  std::array<std::uint8_t, kUdpCanMaxBurstBytes> burst;
  std::array<sockaddr_in, kMaxEndpointCount> peers{};
  std::array<bool, kMaxEndpointCount> peer_talks{};
  std::array<iovec, kMaxBatchFrames * kMaxEndpointCount> iov{};
  std::array<mmsghdr, kMaxBatchFrames * kMaxEndpointCount> msgs{};
  // Only to the ports bound now (a datagram to an empty one costs the kernel a lookup and an
  // ICMP reply on loopback); looked up again every kPeerRescan_ns so that a late joiner hears
  // the bus within that time. Without /proc/net/udp: every port, as before.
  if (bound_ports_only_) {
    const std::uint64_t now_ns = rt::monotonic_ns();
    if (!peers_scanned_ || now_ns - peers_scanned_ns_ >= kPeerRescan_ns) {
      std::uint32_t mask = 0;
      bound_mask_ = udp_bound_ports(address_, base_port_, endpoint_count_, mask) ? mask : ~0U;
      peers_scanned_ = true;
      peers_scanned_ns_ = now_ns;
    }
  }
  bool invalid = false;
  std::array<CanFrame, kMaxBatchFrames> sendable{};
  std::size_t n_sendable = 0;
  for (std::size_t f = 0; f < count; ++f) {
    if (frame_is_valid(frames[f])) {
      sendable[n_sendable++] = frames[f];
    } else {
      invalid = true;
    }
  }
  unsigned peer_count = 0;
  for (std::uint32_t i = 0; i < endpoint_count_ && peer_count < kMaxEndpointCount; ++i) {
    const auto port = static_cast<std::uint16_t>(base_port_ + i);
    if (port == bound_port_ && !receive_own_) continue;
    if ((bound_mask_ & (1U << i)) == 0U) continue;
    peer_talks[peer_count] = (talker_mask_ & (1U << i)) != 0U;
    peers[peer_count++] = loopback_endpoint(address_, port);
  }
  unsigned count_msgs = 0;
  const auto add = [&](sockaddr_in& peer, std::uint8_t* bytes, std::size_t size) {
    iov[count_msgs] = iovec{bytes, size};
    msgs[count_msgs].msg_hdr.msg_name = &peer;
    msgs[count_msgs].msg_hdr.msg_namelen = sizeof(sockaddr_in);
    msgs[count_msgs].msg_hdr.msg_iov = &iov[count_msgs];
    msgs[count_msgs].msg_hdr.msg_iovlen = 1;
    ++count_msgs;
  };
  if (session_ != 0 && n_sendable > 0) {
    // A session bus: each peer gets the send's frames as one burst stamped with the send time,
    // the talkers (the peers on a loop with this one, waiting for these frames) first, then the
    // listeners (a recorder: it orders by the stamp, so it need not have them first).
    const std::size_t size =
        encode_udp_can_burst(sendable.data(), n_sendable, burst, session_, rt::monotonic_ns());
    for (const bool talkers : {true, false}) {
      for (unsigned p = 0; p < peer_count; ++p) {
        if (peer_talks[p] == talkers) add(peers[p], burst.data(), size);
      }
    }
  } else {
    // A plain bus (the ArduPilot SITL format): one datagram per frame to every peer.
    for (std::size_t f = 0; f < n_sendable; ++f) {
      const std::size_t size = encode_udp_can_datagram(sendable[f], datagrams[f], session_);
      for (unsigned p = 0; p < peer_count; ++p) add(peers[p], datagrams[f].data(), size);
    }
  }
  bool would_block = false;
  bool failed = false;
  for (unsigned sent = 0; sent < count_msgs;) {
    const int n = sendmmsg(fd_, msgs.data() + sent, count_msgs - sent, 0);
    if (n > 0) {
      sent += static_cast<unsigned>(n);
      continue;
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
      would_block = true;
    } else if (errno != ECONNREFUSED) {  // a stale ICMP "port unreachable" from an empty slot
      failed = true;
    }
    ++sent;  // that peer missed the frame; go on with the others
  }
  // A full socket buffer may have cost only some peers a frame; it is reported (and counted)
  // as a dropped send all the same, so a sender that retries never goes unnoticed.
  if (invalid) return ErrorCode::kInvalidFrame;
  if (would_block) {
    counters_.tx_dropped += count;
    return ErrorCode::kWouldBlock;
  }
  if (failed) {
    ++counters_.errors;
    return ErrorCode::kIoError;
  }
  counters_.tx += count;
  return ErrorCode::kOk;
}

bool UdpCanPort::next_datagram(std::size_t& index) {
  if (received_next_ >= received_count_ && !take_batch()) return false;
  index = received_next_++;
  return true;
}

bool UdpCanPort::receive_ready() {
  if (holds_received()) return true;
  if (fd_ < 0) return false;
  if (take_batch()) return true;
  // Counted here as receive() would: the error was reported once and is gone from the socket.
  if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNREFUSED)
    ++counters_.errors;
  return false;
}

bool UdpCanPort::take_batch() {
  std::array<detail::ReceiveSlot, kReceiveBatch> slots{};
  for (std::size_t i = 0; i < kReceiveBatch; ++i)
    slots[i] = detail::ReceiveSlot{
        received_[i].data.data(), received_[i].data.size(), 0, {}, &received_[i].source};
  const int n = detail::receive_batch_with_metadata(fd_, slots.data(), kReceiveBatch);
  if (n == 0) errno = EAGAIN;  // not seen with MSG_DONTWAIT; never a stale errno
  if (n <= 0) return false;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    Received& r = received_[i];
    r.size = slots[i].size;
    r.timestamp_us = slots[i].meta.timestamp_us;
    r.has_drop_count = slots[i].meta.has_drop_count;
    r.drop_count = slots[i].meta.drop_count;
    r.truncated = slots[i].meta.truncated;
  }
  received_count_ = static_cast<std::size_t>(n);
  received_next_ = 0;
  return true;
}

ErrorCode UdpCanPort::receive(CanFrame& frame) {
  if (fd_ < 0) return ErrorCode::kNotOpen;
  if (burst_next_ < burst_count_) {  // the rest of a burst, in its order
    frame = burst_[burst_next_++];
    ++counters_.rx;
    return ErrorCode::kOk;
  }
  // Datagrams come a batch per recvmmsg: a lockstep cycle's frames in one system call instead of
  // one each (the recorder's thousand a second in a few dozen).
  for (;;) {
    std::size_t index = 0;
    if (!next_datagram(index)) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return ErrorCode::kEmpty;
      if (errno == EINTR || errno == ECONNREFUSED) continue;
      ++counters_.errors;
      return ErrorCode::kIoError;
    }
    const Received& r = received_[index];
    detail::ReceiveMetadata meta;
    meta.timestamp_us = r.timestamp_us;
    meta.has_drop_count = r.has_drop_count;
    meta.drop_count = r.drop_count;
    meta.truncated = r.truncated;
    const std::uint8_t* buffer = r.data.data();
    const std::size_t size = r.size;
    detail::accumulate_drops(meta, kernel_drops_seen_, counters_.rx_dropped);
    // Bursts exist only on a session bus; on a plain one 0x2937 is a bad magic like any other.
    const bool is_burst = session_ != 0 && size >= 2 && buffer[0] == (kUdpCanBurstMagic & 0xFFU) &&
                          buffer[1] == (kUdpCanBurstMagic >> 8);
    DatagramVerdict verdict = DatagramVerdict::kBadLength;  // a truncated one stays that
    if (!meta.truncated && is_burst) {
      std::size_t count = 0;
      std::uint64_t sent_ns = 0;
      verdict = decode_udp_can_burst(buffer, size, burst_, count, session_, sent_ns);
      if (verdict == DatagramVerdict::kValid) {
        // The send time orders the bus (the senders' one monotonic clock: causal). The receive
        // time is the kernel's wall-clock stamp shifted onto that clock, and a wall-clock
        // adjustment in between shifts it too (seen: 160 us early, which put a frame before the
        // command it answers), so it only overrules a send time far past it: another clock, a
        // bad sender.
        const std::uint64_t sent_us = sent_ns / 1000U;
        const std::uint64_t stamp_us =
            stamp_send_time_ && sent_us <= meta.timestamp_us + kSendTimeSlack_us
                ? sent_us
                : meta.timestamp_us;
        for (std::size_t i = 0; i < count; ++i) burst_[i].timestamp_us = stamp_us;
        frame = burst_[0];
        burst_count_ = count;
        burst_next_ = 1;
      }
    } else if (!meta.truncated) {
      verdict = decode_udp_can_datagram(buffer, size, frame, session_);
      if (verdict == DatagramVerdict::kValid) frame.timestamp_us = meta.timestamp_us;
    }
    if (verdict == DatagramVerdict::kValid) {
      ++counters_.rx;
      note_talker(r.source);
      return ErrorCode::kOk;
    }
    count_reject(verdict);
  }
}

void UdpCanPort::count_reject(DatagramVerdict verdict) {
  switch (verdict) {
    case DatagramVerdict::kValid:
      return;
    case DatagramVerdict::kBadMagic:
      ++rejects_.bad_magic;
      break;
    case DatagramVerdict::kBadCrc:
      ++rejects_.bad_crc;
      break;
    case DatagramVerdict::kBadLength:
      ++rejects_.bad_length;
      break;
    case DatagramVerdict::kInvalidFrame:
      ++rejects_.invalid_frame;
      break;
    case DatagramVerdict::kForeignSession:
      ++rejects_.foreign_session;
      break;
  }
  ++counters_.errors;
}

void UdpCanPort::note_talker(const sockaddr_in& source) {
  const std::uint16_t port = ntohs(source.sin_port);
  if (source.sin_family != AF_INET || source.sin_addr.s_addr != address_ || port < base_port_ ||
      port - base_port_ >= endpoint_count_) {
    return;  // not a port of this bus's range (e.g. a test's own socket elsewhere)
  }
  talker_mask_ |= 1U << static_cast<unsigned>(port - base_port_);
}

}  // namespace sftc::hal
