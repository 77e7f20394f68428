#include "hal/linux/socketcan_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "hal/linux/can_error_frame.hpp"
#include "socket_receive.hpp"

namespace sftc::hal {
namespace {

bool set_int_option(int fd, int level, int name, int value) {
  return setsockopt(fd, level, name, &value, sizeof(value)) == 0;
}

canfd_frame to_kernel_frame(const CanFrame& frame) {
  canfd_frame out{};
  out.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U);
  out.len = frame.len;
  if (frame.fd) out.flags = static_cast<std::uint8_t>(CANFD_FDF | (frame.brs ? CANFD_BRS : 0));
  std::copy_n(frame.data.begin(), frame.len, out.data);
  return out;
}

CanFrame from_kernel_frame(const canfd_frame& in, bool fd) {
  CanFrame frame;
  frame.extended = (in.can_id & CAN_EFF_FLAG) != 0U;
  frame.id = in.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  frame.fd = fd;
  frame.brs = fd && (in.flags & CANFD_BRS) != 0;
  frame.len = std::min<std::uint8_t>(in.len, fd ? kMaxFdLen : kMaxClassicLen);
  std::copy_n(in.data, frame.len, frame.data.begin());
  return frame;
}

}  // namespace

SocketCanPort::~SocketCanPort() {
  if (fd_ >= 0) close(fd_);
}

ErrorCode SocketCanPort::open(const Config& config, std::string& error) {
  const auto fail = [&](ErrorCode code, const std::string& what, int fd) {
    error = "socketcan " + config.interface_name + ": " + what + ": " + std::strerror(errno);
    if (fd >= 0) close(fd);
    return code;
  };
  if (fd_ >= 0) {
    error = "socketcan: port already open";
    return ErrorCode::kInvalidArgument;
  }
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const ErrorCode code = errno == EAFNOSUPPORT ? ErrorCode::kUnsupported : ErrorCode::kIoError;
    return fail(code, "socket(AF_CAN) (kernel without CAN? use --bus udp:PORT)", -1);
  }
  const unsigned int ifindex = if_nametoindex(config.interface_name.c_str());
  if (ifindex == 0) return fail(ErrorCode::kInvalidArgument, "no such interface", fd);

  const can_err_mask_t error_classes = CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
  if (!set_int_option(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1) ||
      !set_int_option(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, 1) ||
      !set_int_option(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS,
                      config.receive_own_messages ? 1 : 0) ||
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_classes, sizeof(error_classes)) != 0 ||
      !detail::enable_receive_metadata(fd)) {
    return fail(ErrorCode::kIoError, "setsockopt", fd);
  }
  ifreq request{};
  std::strncpy(request.ifr_name, config.interface_name.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFFLAGS, &request) != 0) return fail(ErrorCode::kIoError, "SIOCGIFFLAGS", fd);
  if ((request.ifr_flags & IFF_UP) == 0) {
    // Bound to a down interface every write fails with ENETDOWN: refuse at open, with the fix.
    error = "socketcan " + config.interface_name + ": interface is down (ip link set up " +
            config.interface_name + ")";
    close(fd);
    return ErrorCode::kInvalidArgument;
  }
  fd_capable_ =
      ioctl(fd, SIOCGIFMTU, &request) == 0 && request.ifr_mtu >= static_cast<int>(CANFD_MTU);

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(ifindex);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    return fail(ErrorCode::kIoError, "bind", fd);
  }
  fd_ = fd;
  return ErrorCode::kOk;
}

ErrorCode SocketCanPort::send(const CanFrame& frame) {
  if (fd_ < 0) return ErrorCode::kNotOpen;
  if (!frame_is_valid(frame)) return ErrorCode::kInvalidFrame;
  if (state_ == BusState::kBusOff) return ErrorCode::kBusOff;
  if (frame.fd && !fd_capable_) return ErrorCode::kUnsupported;
  const canfd_frame kernel_frame = to_kernel_frame(frame);
  // A classic frame goes out as the CAN_MTU prefix of canfd_frame (same layout up to data[8]).
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
  const ssize_t written = write(fd_, &kernel_frame, size);
  if (written == static_cast<ssize_t>(size)) {
    ++counters_.tx;
    return ErrorCode::kOk;
  }
  // ENOBUFS is the kernel's "TX queue full" on CAN (it does not block even without O_NONBLOCK).
  if (written < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
    ++counters_.tx_dropped;
    return ErrorCode::kWouldBlock;
  }
  ++counters_.errors;
  return ErrorCode::kIoError;
}

ErrorCode SocketCanPort::receive(CanFrame& frame) {
  if (fd_ < 0) return ErrorCode::kNotOpen;
  for (;;) {
    canfd_frame kernel_frame{};
    detail::ReceiveMetadata meta;
    const ssize_t size =
        detail::receive_with_metadata(fd_, &kernel_frame, sizeof(kernel_frame), meta);
    if (size < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return ErrorCode::kEmpty;
      if (errno == EINTR) continue;
      ++counters_.errors;
      return ErrorCode::kIoError;
    }
    detail::accumulate_drops(meta, kernel_drops_seen_, counters_.rx_dropped);
    const bool fd = size == static_cast<ssize_t>(CANFD_MTU);
    if (!fd && size != static_cast<ssize_t>(CAN_MTU)) {
      ++counters_.errors;  // not a CAN frame (CAN XL or a truncated read): nothing to deliver
      continue;
    }
    if ((kernel_frame.can_id & CAN_ERR_FLAG) != 0U) {
      std::uint8_t error_data[8]{};
      std::copy_n(kernel_frame.data, sizeof(error_data), error_data);
      state_ = bus_state_after_error_frame(state_, kernel_frame.can_id, error_data);
      ++counters_.errors;
      continue;
    }
    if ((kernel_frame.can_id & CAN_RTR_FLAG) != 0U) {
      ++counters_.errors;  // remote frames have no place in this protocol
      continue;
    }
    frame = from_kernel_frame(kernel_frame, fd);
    frame.timestamp_us = meta.timestamp_us;
    ++counters_.rx;
    return ErrorCode::kOk;
  }
}

}  // namespace sftc::hal
