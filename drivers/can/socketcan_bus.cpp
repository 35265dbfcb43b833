#include "drivers/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace omnileap::can {

static_assert(sizeof(IdFilter) == sizeof(can_filter), "IdFilter must match struct can_filter");
static_assert(kEffFlag == CAN_EFF_FLAG && kRtrFlag == CAN_RTR_FLAG && kErrFlag == CAN_ERR_FLAG &&
                  kInvFilter == CAN_INV_FILTER,
              "SocketCAN flag bits");
static_assert(kMaxFilters <= CAN_RAW_FILTER_MAX, "too many filters for CAN_RAW_FILTER");

SocketCanBus::SocketCanBus(const char* ifname, const FilterList& filters, const SocketCanOptions& options)
    : filters_(filters), options_(options) {
  std::snprintf(ifname_, sizeof(ifname_), "%s", ifname ? ifname : "");
}

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = BusState::kStopped;
  rx_.clear();
  backlog_.clear();
}

Status SocketCanBus::open() {
  close();
  clearError();
  const size_t len = std::strlen(ifname_);
  if (len == 0 || len >= IFNAMSIZ) {
    setError("'%s': bad CAN interface name (1..%d characters)", ifname_, IFNAMSIZ - 1);
    return Status::kInvalid;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT) {
      setError("%s: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: %s (%s): this kernel has no SocketCAN "
               "(modprobe can_raw; or run the vcan tests in the VM: tests/vm)",
               ifname_, errnoName(e), std::strerror(e));
      return Status::kNotSupported;
    }
    setError("%s: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: %s (%s)", ifname_, errnoName(e), std::strerror(e));
    return Status::kIo;
  }
  auto fail = [&](Status s) {
    ::close(fd);
    return s;
  };

  ifreq ifr;
  std::memset(&ifr, 0, sizeof(ifr));
  std::memcpy(ifr.ifr_name, ifname_, len + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const int e = errno;
    if (e == ENODEV) {
      setError("%s: no such network interface (ENODEV); a virtual one: ip link add dev %s type vcan && "
               "ip link set up %s",
               ifname_, ifname_, ifname_);
      return fail(Status::kNoDevice);
    }
    setError("%s: SIOCGIFINDEX failed: %s (%s)", ifname_, errnoName(e), std::strerror(e));
    return fail(Status::kIo);
  }
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
    setError("%s: interface is down (ENETDOWN); bring it up: ip link set %s up type can bitrate 1000000", ifname_,
             ifname_);
    return fail(Status::kNetDown);
  }

  auto setOpt = [&](int level, int opt, const void* val, socklen_t n, const char* what) {
    if (::setsockopt(fd, level, opt, val, n) == 0) return true;
    const int e = errno;
    setError("%s: setsockopt(%s) failed: %s (%s)", ifname_, what, errnoName(e), std::strerror(e));
    return false;
  };
  if (!filters_.accept_all) {
    can_filter kf[kMaxFilters];
    for (size_t i = 0; i < filters_.count; ++i) {
      kf[i].can_id = filters_.filter[i].can_id;
      kf[i].can_mask = filters_.filter[i].can_mask;
    }
    if (!setOpt(SOL_CAN_RAW, CAN_RAW_FILTER, filters_.count ? kf : nullptr,
                static_cast<socklen_t>(filters_.count * sizeof(can_filter)), "CAN_RAW_FILTER"))
      return fail(Status::kIo);
  }
  const can_err_mask_t em = options_.err_mask & CAN_ERR_MASK;
  if (!setOpt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof(em), "CAN_RAW_ERR_FILTER")) return fail(Status::kIo);
  const int loop = options_.loopback ? 1 : 0;
  if (!setOpt(SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loop, sizeof(loop), "CAN_RAW_LOOPBACK")) return fail(Status::kIo);
  const int own = options_.recv_own_msgs ? 1 : 0;
  if (!setOpt(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own), "CAN_RAW_RECV_OWN_MSGS"))
    return fail(Status::kIo);
  const int one = 1;
  if (!setOpt(SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof(one), "SO_TIMESTAMPNS")) return fail(Status::kIo);
  if (!setOpt(SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one), "SO_RXQ_OVFL")) return fail(Status::kIo);
  if (options_.rcvbuf > 0 &&
      !setOpt(SOL_SOCKET, SO_RCVBUF, &options_.rcvbuf, sizeof(options_.rcvbuf), "SO_RCVBUF"))
    return fail(Status::kIo);

  sockaddr_can addr;
  std::memset(&addr, 0, sizeof(addr));
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) {
    const int e = errno;
    setError("%s: bind failed: %s (%s)", ifname_, errnoName(e), std::strerror(e));
    return fail(e == ENETDOWN ? Status::kNetDown : Status::kIo);
  }
  fd_ = fd;
  kernel_drops_ = 0;
  state_ = BusState::kActive;
  return Status::kOk;
}

SocketCanBus::WriteResult SocketCanBus::writeFrame(const CanFrame& f) {
  can_frame cf;
  std::memset(&cf, 0, sizeof(cf));
  cf.can_id = socketId(f);
  cf.can_dlc = f.dlc;
  if (!f.rtr) std::memcpy(cf.data, f.data, f.dlc);
  const ssize_t n = ::write(fd_, &cf, sizeof(cf));
  if (n == static_cast<ssize_t>(sizeof(cf))) {
    ++counters_.frames_out;
    return WriteResult::kOk;
  }
  if (n >= 0) {  // a raw CAN socket writes whole frames; treat anything else as failure
    ++counters_.io_errors;
    setError("%s: short write (%zd of %zu bytes)", ifname_, n, sizeof(cf));
    return WriteResult::kFailed;
  }
  const int e = errno;
  if (e == ENOBUFS || e == EAGAIN) return WriteResult::kFull;
  ++counters_.io_errors;
  setError("%s: write failed: %s (%s)", ifname_, errnoName(e), std::strerror(e));
  if (e == ENETDOWN || e == ENODEV || e == ENXIO) {
    state_ = BusState::kStopped;
    return WriteResult::kDown;
  }
  return WriteResult::kFailed;
}

void SocketCanBus::flushBacklog() {
  while (const CanFrame* f = backlog_.front()) {
    const WriteResult r = writeFrame(*f);
    if (r == WriteResult::kFull) return;  // retried next tick
    if (r != WriteResult::kOk) ++counters_.tx_dropped;
    backlog_.dropFront();
    if (r == WriteResult::kDown) {  // nothing else will go out either
      counters_.tx_dropped += backlog_.size();
      backlog_.clear();
      return;
    }
  }
}

Status SocketCanBus::send(const CanFrame& frame) {
  if (fd_ < 0) {
    ++counters_.tx_dropped;
    return Status::kNetDown;
  }
  if (!frame.valid() || frame.error) {
    ++counters_.tx_dropped;
    return Status::kInvalid;
  }
  if (!backlog_.empty()) flushBacklog();
  if (backlog_.empty()) {
    switch (writeFrame(frame)) {
      case WriteResult::kOk: return Status::kOk;
      case WriteResult::kDown: ++counters_.tx_dropped; return Status::kNetDown;
      case WriteResult::kFailed: ++counters_.tx_dropped; return Status::kIo;
      case WriteResult::kFull: break;
    }
  }
  ++counters_.tx_queue_full;
  if (state_ == BusState::kBusOff) {
    ++counters_.tx_dropped;
    return Status::kBusOff;
  }
  if (!backlog_.push(frame)) {
    ++counters_.tx_dropped;
    return Status::kTxFull;
  }
  return Status::kQueued;
}

void SocketCanBus::handleError(const CanFrame& f) {
  ++counters_.error_frames;
  last_error_frame_ = decodeErrorFrame(f);
  if (last_error_frame_.restarted) ++counters_.restarts;
  if (last_error_frame_.rx_overflow) ++counters_.dropped;
  setState(stateAfter(state_, last_error_frame_));
}

void SocketCanBus::failRead(int e) {
  ++counters_.io_errors;
  setError("%s: receive failed: %s (%s)%s", ifname_, errnoName(e), std::strerror(e),
           e == ENETDOWN ? ": interface went down" : (e == ENODEV ? ": interface removed" : ""));
  if (e == ENETDOWN || e == ENODEV || e == ENXIO || e == EBADF) state_ = BusState::kStopped;
}

bool SocketCanBus::readBatch() {
  const size_t room = kSocketCanRxQueue - rx_.size();
  if (room == 0) return true;
  const size_t want = room < kSocketCanRxBatch ? room : kSocketCanRxBatch;
  can_frame frames[kSocketCanRxBatch];
  iovec iov[kSocketCanRxBatch];
  mmsghdr msgs[kSocketCanRxBatch];
  constexpr size_t kCtrl = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t)) + 16;
  alignas(cmsghdr) char ctrl[kSocketCanRxBatch][kCtrl];
  std::memset(msgs, 0, sizeof(msgs[0]) * want);
  for (size_t i = 0; i < want; ++i) {
    iov[i] = {&frames[i], sizeof(can_frame)};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = ctrl[i];
    msgs[i].msg_hdr.msg_controllen = kCtrl;
  }
  const int n = ::recvmmsg(fd_, msgs, static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
  if (n < 0) {
    const int e = errno;
    if (e == EAGAIN || e == EINTR) return true;
    failRead(e);
    return state_ != BusState::kStopped;
  }
  for (int i = 0; i < n; ++i) {
    const msghdr& h = msgs[i].msg_hdr;
    if (msgs[i].msg_len != sizeof(can_frame) || (h.msg_flags & MSG_TRUNC)) {
      ++counters_.malformed;
      continue;
    }
    CanFrame f;
    for (cmsghdr* c = CMSG_FIRSTHDR(&h); c; c = CMSG_NXTHDR(const_cast<msghdr*>(&h), c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts;
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        f.timestamp_ns = int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t drops;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        counters_.dropped += uint32_t(drops - kernel_drops_);
        kernel_drops_ = drops;
      }
    }
    const can_frame& k = frames[i];
    if (k.can_dlc > 8) {
      ++counters_.malformed;
      continue;
    }
    f.dlc = k.can_dlc;
    std::memcpy(f.data, k.data, 8);
    if (k.can_id & CAN_ERR_FLAG) {
      f.error = true;
      f.id = k.can_id & CAN_ERR_MASK;
      handleError(f);
      if (!options_.deliver_error_frames) continue;
    } else {
      f.extended = (k.can_id & CAN_EFF_FLAG) != 0;
      f.rtr = (k.can_id & CAN_RTR_FLAG) != 0;
      f.id = k.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      if (f.rtr) std::memset(f.data, 0, 8);
    }
    if (!rx_.push(f)) ++counters_.dropped;  // cannot happen: we read at most `room`
  }
  return true;
}

bool SocketCanBus::receive(CanFrame& frame) {
  if (fd_ < 0) return false;
  if (rx_.empty()) readBatch();
  if (!rx_.pop(frame)) return false;
  if (!frame.error) ++counters_.frames_in;
  return true;
}

PollResult SocketCanBus::poll(int64_t now_ns, int64_t deadline_ns) {
  if (fd_ < 0 || state_ == BusState::kStopped) return PollResult::kDown;
  if (!backlog_.empty()) flushBacklog();
  if (!rx_.empty()) return PollResult::kReady;
  if (!readBatch()) return PollResult::kDown;
  if (!rx_.empty()) return PollResult::kReady;
  WaitTime left = waitTime(now_ns, deadline_ns);
  while (left.sec > 0 || left.nsec > 0) {
    const int rev = waitReadable(fd_, left);
    if (rev < 0) {
      failRead(-rev);
      return state_ == BusState::kStopped ? PollResult::kDown : PollResult::kTimeout;
    }
    if (rev == 0) break;
    if (rev & POLLNVAL) {
      failRead(EBADF);
      return PollResult::kDown;
    }
    // POLLIN or POLLERR: the read reports data or the socket error.
    if (!readBatch()) return PollResult::kDown;
    if (!rx_.empty()) return PollResult::kReady;
    // Only error frames (not delivered) arrived: wait for the rest of the time.
  }
  return PollResult::kTimeout;
}

}  // namespace omnileap::can
