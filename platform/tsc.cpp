#include "platform/tsc.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace omnileap::platform {

TscCalibration calibrateTsc(int64_t window_ns) {
  TscCalibration c;
  if (window_ns < 1000000) window_ns = 1000000;
  // Pair each TSC read with the clock read closest to it: the clock read
  // between two TSC reads, from the pair with the smallest gap (a preemption
  // inside a pair would otherwise bias the slope).
  auto sample = [](uint64_t& tsc, int64_t& ns) {
    uint64_t best_gap = ~uint64_t(0);
    for (int i = 0; i < 5; ++i) {
      const uint64_t a = readTsc();
      const int64_t t = monotonicNs();
      const uint64_t b = readTsc();
      if (b - a < best_gap) {
        best_gap = b - a;
        tsc = a + (b - a) / 2;
        ns = t;
      }
    }
  };
  uint64_t t0 = 0, t1 = 0;
  int64_t n0 = 0, n1 = 0;
  sample(t0, n0);
  while (monotonicNs() - n0 < window_ns) {
  }
  sample(t1, n1);
  if (t1 <= t0 || n1 <= n0) return c;
  c.ns_per_tick = double(n1 - n0) / double(t1 - t0);
  c.tsc0 = t1;
  c.ns0 = n1;
  c.ok = true;
  return c;
}

bool tscInvariant() {
#if defined(__x86_64__) || defined(__i386__)
  unsigned a = 0, b = 0, cx = 0, d = 0;
  if (!__get_cpuid(0x80000000u, &a, &b, &cx, &d) || a < 0x80000007u) return false;
  __get_cpuid(0x80000007u, &a, &b, &cx, &d);
  return (d & (1u << 8)) != 0;
#else
  return false;
#endif
}

}  // namespace omnileap::platform
