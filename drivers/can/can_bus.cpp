// Shared pieces of the CanBus base class and the buses' wait primitive.
#include "drivers/can/can_bus.hpp"

#include <poll.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cstdarg>
#include <cstdio>

namespace omnileap::can {

void CanBus::setError(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(last_error_, sizeof(last_error_), fmt, ap);
  va_end(ap);
}

int waitReadable(int fd, WaitTime& remaining) {
  for (;;) {
    timespec ts{static_cast<time_t>(remaining.sec), static_cast<long>(remaining.nsec)};
    pollfd p{fd, POLLIN, 0};
    // Raw syscall: the kernel updates ts with the unslept time.
    const long n = ::syscall(SYS_ppoll, &p, 1UL, &ts, nullptr, 0UL);
    remaining.sec = ts.tv_sec;
    remaining.nsec = ts.tv_nsec;
    if (n > 0) return p.revents;
    if (n == 0) {
      remaining = {0, 0};
      return 0;
    }
    if (errno != EINTR) return -errno;
  }
}

const char* errnoName(int e) {
  switch (e) {
    case EAFNOSUPPORT: return "EAFNOSUPPORT";
    case EPROTONOSUPPORT: return "EPROTONOSUPPORT";
    case ENODEV: return "ENODEV";
    case ENXIO: return "ENXIO";
    case ENOENT: return "ENOENT";
    case ENETDOWN: return "ENETDOWN";
    case ENETUNREACH: return "ENETUNREACH";
    case ENOBUFS: return "ENOBUFS";
    case EAGAIN: return "EAGAIN";
    case EIO: return "EIO";
    case EACCES: return "EACCES";
    case EPERM: return "EPERM";
    case EBUSY: return "EBUSY";
    case ENOTTY: return "ENOTTY";
    case EINVAL: return "EINVAL";
    case EBADF: return "EBADF";
    case ENOPROTOOPT: return "ENOPROTOOPT";
    case EMSGSIZE: return "EMSGSIZE";
    default: break;
  }
  static char buf[24];
  std::snprintf(buf, sizeof(buf), "errno %d", e);
  return buf;
}

}  // namespace omnileap::can
