// The control thread's loop: tick after tick, either back to back (stage
// costs) or paced at the real period with clock_nanosleep(TIMER_ABSTIME) on
// absolute deadlines (tick jitter). After each tick an optional hook runs
// (the built-in model's step, the timing recorder); it is not a firmware
// stage and is not inside any stage's measurement. No heap.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/app/firmware_app.hpp"

namespace omnileap::fw {

struct LoopHooks {
  void (*after_tick)(void* ctx) = nullptr;
  void* ctx = nullptr;
  const std::atomic<bool>* stop = nullptr;  // checked once per tick
};

// Runs `ticks` ticks (0 = until *hooks.stop). Returns the ticks run.
uint64_t runLoop(FirmwareApp& app, platform::Clock& clock, uint64_t ticks, bool paced, const LoopHooks& hooks);

}  // namespace omnileap::fw
