#include "platform/realtime.hpp"

#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace omnileap::platform {
namespace {

RtResult fail(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
RtResult fail(const char* fmt, ...) {
  RtResult r;
  r.ok = false;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(r.message, sizeof r.message, fmt, ap);
  va_end(ap);
  return r;
}

const char* errText(int e) {
  switch (e) {
    case EPERM: return "EPERM: not permitted (unprivileged user or container without the capability)";
    case ENOMEM: return "ENOMEM: RLIMIT_MEMLOCK too small";
    case EINVAL: return "EINVAL: invalid argument";
    case EAGAIN: return "EAGAIN: resource temporarily unavailable";
    default: return std::strerror(e);
  }
}

}  // namespace

RtResult lockMemory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return RtResult{};
  const int e = errno;
  rlimit rl{};
  getrlimit(RLIMIT_MEMLOCK, &rl);
  return fail("warning: mlockall failed (%s, RLIMIT_MEMLOCK %llu KiB): memory may be paged; run as root or raise "
              "memlock",
              errText(e), (unsigned long long)(rl.rlim_cur / 1024));
}

RtResult setFifoPriority(int priority) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi)
    return fail("warning: SCHED_FIFO priority %d outside %d..%d: staying SCHED_OTHER", priority, lo, hi);
  sched_param sp{};
  sp.sched_priority = priority;
  const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (e == 0) return RtResult{};
  return fail("warning: SCHED_FIFO %d not set (%s): running SCHED_OTHER, expect jitter", priority, errText(e));
}

RtResult pinToCpu(int cpu) {
  const int n = CPU_SETSIZE;
  if (cpu < 0 || cpu >= n) return fail("warning: CPU %d out of range: thread not pinned", cpu);
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0 && !CPU_ISSET(cpu, &allowed))
    return fail("warning: CPU %d is not available to this process (%d usable): thread not pinned", cpu,
                CPU_COUNT(&allowed));
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  if (e == 0) return RtResult{};
  return fail("warning: pinning to CPU %d failed (%s): thread not pinned", cpu, errText(e));
}

// Not inlined, and the empty asm "uses" the buffer, so the compiler can
// neither drop the touches nor turn the recursion into a loop in one frame.
__attribute__((noinline)) static void touchStack(size_t bytes) {
  constexpr size_t kChunk = 16 * 1024;
  unsigned char buf[kChunk];
  for (size_t i = 0; i < kChunk; i += 4096) buf[i] = 1;
  buf[kChunk - 1] = 1;
  asm volatile("" : : "r"(buf) : "memory");
  if (bytes > kChunk) touchStack(bytes - kChunk);
  asm volatile("" : : "r"(buf) : "memory");
}

RtResult prefaultStack(size_t bytes) {
  rlimit rl{};
  if (getrlimit(RLIMIT_STACK, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && bytes + 64 * 1024 > rl.rlim_cur)
    return fail("warning: stack pre-fault of %zu KiB exceeds RLIMIT_STACK %llu KiB: not pre-faulted", bytes / 1024,
                (unsigned long long)(rl.rlim_cur / 1024));
  touchStack(bytes);
  return RtResult{};
}

int usableCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return CPU_COUNT(&set);
}

void sleepUntil(int64_t deadline_ns) {
  timespec ts;
  ts.tv_sec = time_t(deadline_ns / 1000000000LL);
  ts.tv_nsec = long(deadline_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace omnileap::platform
