#include "firmware/runtime/rt_env.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <cstring>

#include "omnileap_config.hpp"
#include "platform/realtime.hpp"

namespace omnileap::fwrt {

void RtWarnings::add(const char* s) {
  if (size >= kMax) return;
  std::snprintf(text[size], kCap, "%s", s);
  ++size;
}

void setupRealtime(const char* prog, bool no_rt, int cpu, int priority, RtWarnings& w, bool* fifo, bool* pinned) {
  w = RtWarnings{};
  *fifo = false;
  *pinned = false;
  if (no_rt) {
    w.add("warning: --no-rt: no mlockall, no SCHED_FIFO, not pinned, stack not pre-faulted");
    std::fprintf(stderr, "%s: %s\n", prog, w.text[0]);
    return;
  }
  auto add = [&](const platform::RtResult& r) {
    if (!r.ok) w.add(r.message);
    return r.ok;
  };
  add(platform::lockMemory());
  add(platform::prefaultStack(size_t(config::kTiming.stack_prefault_bytes)));
  *pinned = add(platform::pinToCpu(cpu));
  if (priority > 0)
    *fifo = add(platform::setFifoPriority(priority));
  else
    w.add("note: SCHED_OTHER (--priority 0): stage costs are measured without real-time priority");
  for (int i = 0; i < w.size; ++i) std::fprintf(stderr, "%s: %s\n", prog, w.text[i]);
}

long involuntarySwitches() {
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) != 0) return -1;
  return ru.ru_nivcsw;
}

}  // namespace omnileap::fwrt
