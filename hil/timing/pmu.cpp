#include "hil/timing/pmu.hpp"

#include <linux/perf_event.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace omnileap::hil::timing {

namespace {
int openInstructions() {
  perf_event_attr attr;
  std::memset(&attr, 0, sizeof attr);
  attr.size = sizeof attr;
  attr.type = PERF_TYPE_HARDWARE;
  attr.config = PERF_COUNT_HW_INSTRUCTIONS;
  attr.exclude_kernel = 1;
  attr.exclude_hv = 1;
  return int(syscall(SYS_perf_event_open, &attr, 0, -1, -1, 0));
}
}  // namespace

PmuStatus probePmu() {
  PmuStatus s;
  const int fd = openInstructions();
  if (fd < 0) {
    std::snprintf(s.reason, sizeof s.reason, "perf_event_open(instructions): %s", std::strerror(errno));
    return s;
  }
  long long v = 0;
  if (::read(fd, &v, sizeof v) != ssize_t(sizeof v)) {
    std::snprintf(s.reason, sizeof s.reason, "perf_event_open(instructions): opened, but read failed: %s",
                  std::strerror(errno));
  } else {
    s.available = true;
  }
  ::close(fd);
  return s;
}

InstructionCounter::~InstructionCounter() {
  if (fd_ >= 0) ::close(fd_);
}

bool InstructionCounter::open() {
  if (fd_ < 0) fd_ = openInstructions();
  return fd_ >= 0;
}

int64_t InstructionCounter::read() const {
  if (fd_ < 0) return -1;
  long long v = 0;
  if (::read(fd_, &v, sizeof v) != ssize_t(sizeof v)) return -1;
  return int64_t(v);
}

}  // namespace omnileap::hil::timing
