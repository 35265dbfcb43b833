// The host side of omnileap-fw's real-time set-up and of its timing report:
// the control thread's RT environment (platform/, each step degrading with a
// one-line warning), the --stress busy thread for the other core, and what
// the machine took from the control thread (involuntary switches, steal/irq).
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace omnileap::fwtool {

// Real-time set-up of the calling (control) thread: mlockall, stack
// pre-fault, pinning to `cpu`, SCHED_FIFO `priority` (0: SCHED_OTHER);
// no_rt: none of them. Warnings go to stderr and are returned.
// *fifo: whether SCHED_FIFO is in force afterwards; *pinned: whether pinned.
std::vector<std::string> setupRealtime(bool no_rt, int cpu, int priority, bool* fifo, bool* pinned);

// Involuntary context switches of the calling thread so far (-1: unknown).
long involuntarySwitches();

// Steal + irq + softirq time (ms) of one CPU from /proc/stat (-1: unreadable).
// Steal is time the hypervisor ran something else while this vCPU wanted to run.
struct CpuLost {
  double steal_ms = -1, irq_ms = -1;
};
CpuLost cpuLost(int cpu);

// The core that is not `cpu` on a 2-core machine.
inline int otherCpu(int cpu) { return cpu == 0 ? 1 : 0; }

// The --stress load on `cpu` until *stop; *ran_on = the core it ran on.
void busyLoop(std::atomic<bool>* stop, int cpu, std::atomic<int>* ran_on);

}  // namespace omnileap::fwtool
