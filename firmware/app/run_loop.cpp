#include "firmware/app/run_loop.hpp"

#include "platform/realtime.hpp"

namespace omnileap::fw {

uint64_t runLoop(FirmwareApp& app, platform::Clock& clock, uint64_t ticks, bool paced, const LoopHooks& hooks) {
  uint64_t n = 0;
  // Paced: the first deadline one period from now, then every period on the
  // absolute grid (no drift); sleepUntil uses CLOCK_MONOTONIC, so the Clock
  // must be on that timeline (MonotonicClock, or a TscClock calibrated to it).
  // The period is the scheduler's: the wall tick (AppConfig::wall_period_ns).
  int64_t ideal = clock.now_ns() + (paced ? app.scheduler().periodNs() : 0);
  while (ticks == 0 || n < ticks) {
    if (hooks.stop && hooks.stop->load(std::memory_order_relaxed)) break;
    if (paced) {
      platform::sleepUntil(ideal);
      ideal = app.tick(ideal);
    } else {
      app.tick(clock.now_ns());  // back to back: every tick starts "on time"
    }
    if (hooks.after_tick) hooks.after_tick(hooks.ctx);
    ++n;
  }
  return n;
}

}  // namespace omnileap::fw
