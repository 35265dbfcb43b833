// Real-time set-up of the control thread on Linux: locked memory, SCHED_FIFO,
// CPU pinning, a pre-faulted stack, and the absolute-deadline sleep of the
// 1 kHz tick. Every set-up call returns an RtResult: ok, or a one-line
// warning naming what was not done and why (EPERM as an unprivileged user,
// a container without CAP_SYS_NICE, a CPU that does not exist...). Nothing
// aborts and nothing is changed silently: the caller prints the warning and
// runs on with the behaviour the warning describes. No heap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace omnileap::platform {

struct RtResult {
  bool ok = true;
  char message[200] = {0};  // "" when ok; otherwise one line, no '\n'
};

// mlockall(MCL_CURRENT | MCL_FUTURE): no page of the process is swapped out
// or lazily faulted in later (needs CAP_IPC_LOCK or a large RLIMIT_MEMLOCK).
RtResult lockMemory();

// SCHED_FIFO at `priority` (1..99) for the calling thread.
RtResult setFifoPriority(int priority);

// Pins the calling thread to one CPU.
RtResult pinToCpu(int cpu);

// Touches `bytes` of stack below the caller's frame so the loop never takes a
// page fault on its stack (effective together with lockMemory()).
RtResult prefaultStack(size_t bytes);

// Number of CPUs this process may run on (its affinity mask).
int usableCpus();

// Sleeps until the absolute CLOCK_MONOTONIC time deadline_ns
// (clock_nanosleep TIMER_ABSTIME, restarted on EINTR). Returns at or after
// the deadline; returns at once if the deadline has passed.
void sleepUntil(int64_t deadline_ns);

}  // namespace omnileap::platform
