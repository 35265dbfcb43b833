#include "rt_env.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "omnileap_config.hpp"
#include "platform/realtime.hpp"

namespace omnileap::fwtool {

// Real-time set-up of the calling (control) thread; warnings to stderr.
// *fifo: whether SCHED_FIFO is in force afterwards; *pinned: whether pinned.
std::vector<std::string> setupRealtime(bool no_rt, int cpu, int priority, bool* fifo, bool* pinned) {
  std::vector<std::string> w;
  *fifo = false;
  *pinned = false;
  if (no_rt) {
    w.push_back("warning: --no-rt: no mlockall, no SCHED_FIFO, not pinned, stack not pre-faulted");
    std::fprintf(stderr, "omnileap-fw: %s\n", w.back().c_str());
    return w;
  }
  auto add = [&](const platform::RtResult& r) {
    if (!r.ok) w.push_back(r.message);
    return r.ok;
  };
  add(platform::lockMemory());
  add(platform::prefaultStack(size_t(config::kTiming.stack_prefault_bytes)));
  *pinned = add(platform::pinToCpu(cpu));
  if (priority > 0)
    *fifo = add(platform::setFifoPriority(priority));
  else
    w.push_back("note: SCHED_OTHER (--priority 0): stage costs are measured without real-time priority");
  for (const auto& s : w) std::fprintf(stderr, "omnileap-fw: %s\n", s.c_str());
  return w;
}

long involuntarySwitches() {
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) != 0) return -1;
  return ru.ru_nivcsw;
}

CpuLost cpuLost(int cpu) {
  CpuLost c;
  FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return c;
  char line[512];
  const std::string want = "cpu" + std::to_string(cpu) + " ";
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, want.c_str(), want.size()) != 0) continue;
    unsigned long long v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    if (std::sscanf(line + want.size(), "%llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4],
                    &v[5], &v[6], &v[7]) == 8) {
      const double ms_per_tick = 1000.0 / double(sysconf(_SC_CLK_TCK));
      c.steal_ms = double(v[7]) * ms_per_tick;
      c.irq_ms = double(v[5] + v[6]) * ms_per_tick;
    }
    break;
  }
  std::fclose(f);
  return c;
}

// The --stress load: SCHED_OTHER (it is spawned by the control thread and
// would inherit SCHED_FIFO; an RT busy loop would also eat the RT bandwidth
// the kernel shares between cores and throttle the control thread).
void busyLoop(std::atomic<bool>* stop, int cpu, std::atomic<int>* ran_on) {
  sched_param sp{};
  sp.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  const platform::RtResult r = platform::pinToCpu(cpu);
  if (!r.ok) std::fprintf(stderr, "omnileap-fw: --stress: %s\n", r.message);
  ran_on->store(sched_getcpu());
  volatile uint64_t x = 0;
  while (!stop->load(std::memory_order_relaxed)) x = x + 1;
}

}  // namespace omnileap::fwtool
