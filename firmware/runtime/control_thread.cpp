#include "firmware/runtime/control_thread.hpp"

#include <sched.h>

#include "omnileap_config.hpp"

namespace omnileap::fwrt {

namespace {
void* controlEntry(void* p) {
  ControlRun& r = *static_cast<ControlRun*>(p);
  setupRealtime(r.prog, r.no_rt, r.cpu, r.priority, r.warnings, &r.fifo, &r.pinned);
  if (r.on_start) r.on_start(r.start_ctx, r.fifo);
  const long cs0 = involuntarySwitches();
  r.ran = fw::runLoop(*r.app, *r.clock, r.ticks, r.paced, r.hooks);
  r.involuntary_switches = involuntarySwitches() - cs0;
  r.control_cpu = sched_getcpu();
  r.done.store(true);
  return nullptr;
}
}  // namespace

void configureControl(ControlRun& run, const char* prog, const RunOptions& o, fw::FirmwareApp& app,
                      platform::Clock& clock, uint64_t ticks, bool paced, const std::atomic<bool>* stop) {
  run.prog = prog;
  run.app = &app;
  run.clock = &clock;
  run.ticks = ticks;
  run.paced = paced;
  run.hooks.stop = stop;
  run.no_rt = o.no_rt;
  run.cpu = o.cpu;
  run.priority = o.priority < 0 ? config::kTiming.rt_priority : o.priority;
}

bool startControl(ControlRun& run, pthread_t* thread) {
  return pthread_create(thread, nullptr, &controlEntry, &run) == 0;
}

void joinControl(pthread_t thread) { pthread_join(thread, nullptr); }

}  // namespace omnileap::fwrt
