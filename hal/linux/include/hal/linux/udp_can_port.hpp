#pragma once
// CAN over UDP on the loopback interface, for hosts whose kernel has no AF_CAN.
//
// Fan-out with SocketCAN semantics and no broker: a bus is the port range
// [base_port, base_port + endpoint_count). Each endpoint binds the first free port of the range
// and sends every frame as one datagram to each other port of the range (unbound ports simply
// discard it; with bound_ports_only, to the bound ones only), and to its own port only when
// receive_own_messages is set; on a session bus each peer gets a send's frames as one burst
// datagram instead, the peers that talk to it first (udp_can_datagram.hpp). So
// every other endpoint sees each frame and the sender does not, as on a vcan with
// CAN_RAW_RECV_OWN_MSGS off.
// `--bus udp:PORT` gives the base port. Only 127.0.0.0/8 addresses are accepted: this transport
// must never put frames on a real network.
#include <netinet/in.h>

#include <array>
#include <cstdint>
#include <string>

#include "hal/linux/pollable_can_port.hpp"
#include "hal/linux/udp_can_datagram.hpp"

namespace sftc::hal {

/// Which ports of [base_port, base_port + count) have a UDP socket bound on `address` (network
/// byte order) or on any address, from /proc/net/udp: bit i for base_port + i. False (mask
/// untouched) when the table cannot be read.
bool udp_bound_ports(std::uint32_t address, std::uint16_t base_port, std::uint16_t count,
                     std::uint32_t& mask);

class UdpCanPort final : public PollableCanPort {
 public:
  static constexpr std::uint16_t kDefaultEndpointCount = 4;
  static constexpr std::uint16_t kMaxEndpointCount = 16;

  struct Config {
    std::string address = "127.0.0.1";  ///< must be in 127.0.0.0/8
    std::uint16_t base_port = 0;
    std::uint16_t endpoint_count = kDefaultEndpointCount;  ///< processes the bus can hold (2..16)
    bool receive_own_messages = false;
    /// A run's own bus: every datagram carries it, others' are dropped (counted). 0: none.
    std::uint32_t session = 0;
    /// Send only to the ports bound at the last look at /proc/net/udp (every 20 ms; a late
    /// joiner hears the bus within that), not to empty ones. Off: every port, no look-up on the
    /// send path (the real-time loops).
    bool bound_ports_only = false;
    /// Frames of a burst carry the time their sender sent them (its sent_ns, never later than
    /// the receive time) instead of the kernel's receive time: a recorder that orders the bus by
    /// it logs every answer after what it answers (bus.log). Single-frame datagrams keep theirs.
    bool stamp_send_time = false;
  };

  /// Datagrams dropped by receive(), each also counted in counters().errors.
  struct RejectCounters {
    std::uint64_t bad_magic = 0;
    std::uint64_t bad_crc = 0;
    std::uint64_t bad_length = 0;
    std::uint64_t invalid_frame = 0;
    std::uint64_t foreign_session = 0;  ///< well-formed datagrams of another run
  };

  UdpCanPort() = default;
  ~UdpCanPort() override;
  UdpCanPort(const UdpCanPort&) = delete;
  UdpCanPort& operator=(const UdpCanPort&) = delete;

  /// Binds the first free port of the range; on failure returns the reason in error.
  ErrorCode open(const Config& config, std::string& error);
  std::uint16_t bound_port() const { return bound_port_; }
  const RejectCounters& rejects() const { return rejects_; }

  ErrorCode send(const CanFrame& frame) override;
  ErrorCode send_all(const CanFrame* frames, std::size_t count) override;
  /// Takes up to kReceiveBatch datagrams per system call and hands them out one by one: a
  /// caller that waits on read_fd() must first receive() until kEmpty or until holds_received()
  /// is false (the lockstep plant, which stops at the command), or it waits for frames already
  /// taken from the socket.
  ErrorCode receive(CanFrame& frame) override;
  BusState state() const override { return BusState::kErrorActive; }  // no bus errors on UDP
  const CanCounters& counters() const override { return counters_; }
  int read_fd() const override { return fd_; }
  bool holds_received() const override {
    return burst_next_ < burst_count_ || received_next_ < received_count_;
  }
  bool receive_ready() override;

 private:
  static constexpr std::size_t kMaxBatchFrames = 4;
  static_assert(kMaxBatchFrames <= kUdpCanMaxBurstFrames, "a send batch is one burst");
  /// Datagrams one recvmmsg takes: a lockstep cycle's frames, or a recorder's millisecond.
  static constexpr std::size_t kReceiveBatch = 32;
  ErrorCode send_batch(const CanFrame* frames, std::size_t count);
  /// The next received datagram, from the batch or from one recvmmsg; false with errno.
  bool next_datagram(std::size_t& index);
  /// One recvmmsg into the (handed-out) batch; false with errno when it took nothing.
  bool take_batch();
  static constexpr std::size_t kMaxReceivedBytes = kUdpCanMaxBurstBytes > kUdpCanMaxDatagramBytes
                                                       ? kUdpCanMaxBurstBytes
                                                       : kUdpCanMaxDatagramBytes;
  struct Received {
    std::array<std::uint8_t, kMaxReceivedBytes + 1> data{};  ///< + 1: oversize shows
    std::size_t size = 0;
    std::uint64_t timestamp_us = 0;
    bool has_drop_count = false, truncated = false;
    std::uint32_t drop_count = 0;
    sockaddr_in source{};  ///< the sender
  };
  std::array<Received, kReceiveBatch> received_{};
  std::size_t received_count_ = 0, received_next_ = 0;
  /// A received burst's frames not yet handed out: burst_[burst_next_ .. burst_count_).
  std::array<CanFrame, kUdpCanMaxBurstFrames> burst_{};
  std::size_t burst_count_ = 0, burst_next_ = 0;
  /// Which ports of the range valid frames came from (bit i: base_port + i): the peers on a loop
  /// with this one. On a session bus they get each send's burst before the others (a recorder,
  /// which never sends): the peer waiting for the frames does not wait for the recorder's copy
  /// too, and the recorder orders the bus by the bursts' send times (stamp_send_time).
  std::uint32_t talker_mask_ = 0;
  /// A valid frame came from `source`: its port of the range is a talker from now on.
  void note_talker(const sockaddr_in& source);
  /// receive()'s verdict counting, for one datagram.
  void count_reject(DatagramVerdict verdict);
  /// Which ports of the range were bound at the last look (bit i: base_port + i).
  static constexpr std::uint64_t kPeerRescan_ns = 20000000;  ///< 20 ms
  std::uint32_t bound_mask_ = ~0U;
  bool peers_scanned_ = false;
  std::uint64_t peers_scanned_ns_ = 0;

  int fd_ = -1;
  std::uint32_t address_ = 0;  ///< network byte order
  std::uint16_t base_port_ = 0;
  std::uint16_t endpoint_count_ = 0;
  std::uint16_t bound_port_ = 0;
  bool receive_own_ = false;
  bool bound_ports_only_ = false;
  bool stamp_send_time_ = false;
  std::uint32_t session_ = 0;
  std::uint32_t kernel_drops_seen_ = 0;
  CanCounters counters_;
  RejectCounters rejects_;
};

}  // namespace sftc::hal
