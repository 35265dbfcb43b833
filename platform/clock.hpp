// Time sources behind one interface, so the scheduler can be driven by the
// real monotonic clock on the robot and by a scripted fake clock in tests.
// now_ns() is nanoseconds on a monotonic timeline with an arbitrary origin.
#pragma once

#include <cstdint>
#include <ctime>

namespace omnileap::platform {

class Clock {
 public:
  virtual int64_t now_ns() = 0;

 protected:
  ~Clock() = default;
};

// CLOCK_MONOTONIC (vDSO: no system call on x86-64 Linux).
inline int64_t monotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000LL + int64_t(ts.tv_nsec);
}

class MonotonicClock final : public Clock {
 public:
  int64_t now_ns() override { return monotonicNs(); }
};

}  // namespace omnileap::platform
