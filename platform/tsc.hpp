// The CPU's time-stamp counter as a cheap clock, calibrated against
// CLOCK_MONOTONIC. Only meaningful on CPUs with an invariant TSC (constant
// rate across frequency changes and cores; /proc/cpuinfo flags
// constant_tsc nonstop_tsc); tscInvariant() says whether this one has it.
// On other architectures readTsc() falls back to CLOCK_MONOTONIC in ns.
#pragma once

#include <cstdint>

#include "platform/clock.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace omnileap::platform {

inline uint64_t readTsc() {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return uint64_t(monotonicNs());
#endif
}

struct TscCalibration {
  double ns_per_tick = 1.0;   // slope
  uint64_t tsc0 = 0;          // TSC at the reference point
  int64_t ns0 = 0;            // CLOCK_MONOTONIC at the reference point
  bool ok = false;            // false: TSC not advancing / not usable
};

// Measures the TSC rate against CLOCK_MONOTONIC over `window_ns` (busy wait;
// 20 ms gives ~1e-5 relative accuracy on an idle core).
TscCalibration calibrateTsc(int64_t window_ns = 20000000);

// True when CPUID reports an invariant TSC (leaf 0x80000007, EDX bit 8).
bool tscInvariant();

// A Clock reading the TSC, converted with a calibration.
class TscClock final : public Clock {
 public:
  explicit TscClock(const TscCalibration& c) : c_(c) {}
  int64_t now_ns() override {
    return c_.ns0 + int64_t(double(readTsc() - c_.tsc0) * c_.ns_per_tick);
  }
  const TscCalibration& calibration() const { return c_; }

 private:
  TscCalibration c_;
};

}  // namespace omnileap::platform
