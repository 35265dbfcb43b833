#include "host_load.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "platform/realtime.hpp"

namespace omnileap::fwsim {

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
  if (!r.ok) std::fprintf(stderr, "omnileap-fw-sim: --stress: %s\n", r.message);
  ran_on->store(sched_getcpu());
  volatile uint64_t x = 0;
  while (!stop->load(std::memory_order_relaxed)) x = x + 1;
}

}  // namespace omnileap::fwsim
