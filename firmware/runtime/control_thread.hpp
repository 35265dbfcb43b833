// The control thread of both firmware binaries: a thread of its own (so the
// process's main thread and its default policy are left alone) that sets up
// its real-time environment (rt_env), then runs the 1 kHz loop
// (firmware/app/run_loop) until the ticks are done or *hooks.stop. The
// caller's thread stays free for the host tool's progress output. pthread,
// no heap.
#pragma once

#include <pthread.h>

#include <atomic>
#include <cstdint>

#include "firmware/app/firmware_app.hpp"
#include "firmware/app/run_loop.hpp"
#include "firmware/runtime/rt_env.hpp"
#include "firmware/runtime/run_options.hpp"
#include "platform/clock.hpp"

namespace omnileap::fwrt {

struct ControlRun {
  // ---- inputs
  const char* prog = "omnileap-fw";
  fw::FirmwareApp* app = nullptr;
  platform::Clock* clock = nullptr;
  uint64_t ticks = 0;  // 0: until *hooks.stop
  bool paced = true;
  fw::LoopHooks hooks;
  bool no_rt = false;
  int cpu = 1;
  int priority = 80;
  // Called in the control thread after the real-time set-up, before the
  // first tick (the host tool starts its RT-throttling breather there).
  void (*on_start)(void* ctx, bool fifo) = nullptr;
  void* start_ctx = nullptr;

  // ---- results (read after join)
  RtWarnings warnings;
  bool fifo = false, pinned = false;
  uint64_t ran = 0;
  int control_cpu = -1;  // the core the loop ended on
  long involuntary_switches = 0;
  std::atomic<bool> done{false};
};

// The inputs of `run` from the shared options (--no-rt, --cpu, --priority,
// defaulting to the config's priority); the loop stops after `ticks` (0: only
// on *stop) and is paced at the real period unless !paced.
void configureControl(ControlRun& run, const char* prog, const RunOptions& o, fw::FirmwareApp& app,
                      platform::Clock& clock, uint64_t ticks, bool paced, const std::atomic<bool>* stop);

// Starts the control thread; false if it could not be created.
bool startControl(ControlRun& run, pthread_t* thread);
void joinControl(pthread_t thread);

}  // namespace omnileap::fwrt
