// The control thread's real-time environment (platform/), each step
// degrading with a one-line warning: locked memory, a pre-faulted stack,
// pinning to one core, SCHED_FIFO. The warnings are printed on stderr and
// kept (fixed storage) for a report.
#pragma once

#include <cstddef>

namespace omnileap::fwrt {

struct RtWarnings {
  static constexpr int kMax = 6;
  static constexpr size_t kCap = 200;
  char text[kMax][kCap] = {};
  int size = 0;
  void add(const char* s);
};

// Real-time set-up of the calling (control) thread: mlockall, stack
// pre-fault, pinning to `cpu`, SCHED_FIFO `priority` (0: SCHED_OTHER);
// no_rt: none of them. Each warning goes to stderr as "<prog>: <warning>".
// *fifo: whether SCHED_FIFO is in force afterwards; *pinned: whether pinned.
void setupRealtime(const char* prog, bool no_rt, int cpu, int priority, RtWarnings& w, bool* fifo, bool* pinned);

// The core that is not `cpu` on a 2-core machine (logger, host load).
inline int otherCpu(int cpu) { return cpu == 0 ? 1 : 0; }

// Involuntary context switches of the calling thread so far (-1: unknown).
long involuntarySwitches();

}  // namespace omnileap::fwrt
