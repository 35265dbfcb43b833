// Cooperative, run-to-completion scheduler of the 1 kHz tick.
//
// runTick(ideal_start) runs, in table order, every stage due on this tick,
// timing each with the Clock (one clock read between two stages: the end of
// one is the start of the next). Policies on an overrun (run > budget):
//  - always: the stage's overrun counter and consecutive-overrun count rise;
//  - the skippable stages after it in this tick are skipped (counted in their
//    `skipped`), so the tick gives time back instead of piling up;
//  - a required stage that overruns max_consecutive ticks in a row (its
//    K-th consecutive overrun, exactly) calls the safe-state callback once;
//    the count restarts after a run inside the budget.
// Tick accounting: jitter = actual start - ideal start; a tick that starts
// one or more whole periods late has missed those slots (counted in
// `missed`), and the next ideal start skips them rather than running
// catch-up ticks back to back.
//
// All state is inside the object (no heap); counters are published through
// seqlocks (perf_counters.hpp) after every stage, readable from any thread.
#pragma once

#include <cstdint>

#include "firmware/scheduler/perf_counters.hpp"
#include "firmware/scheduler/stage.hpp"
#include "platform/clock.hpp"

namespace omnileap::fw {

using SafeStateFn = void (*)(void* ctx, int stage_index);

struct SchedulerConfig {
  int64_t period_ns = 1000000;
  uint32_t max_consecutive_overruns = 3;
  SafeStateFn on_safe_state = nullptr;
  void* safe_ctx = nullptr;
};

class Scheduler {
 public:
  Scheduler(platform::Clock& clock, const SchedulerConfig& cfg);

  // Adds a stage (table order = run order); its function is def.fn, called
  // with ctx. False when full or invalid.
  bool addStage(const StageDef& def, void* ctx);
  // All stages of a table, each with the same context; false on any failure.
  template <int N>
  bool addStages(const StageDef (&table)[N], void* ctx) {
    for (int i = 0; i < N; ++i)
      if (!addStage(table[i], ctx)) return false;
    return true;
  }

  // Runs one tick meant to start at ideal_start_ns; returns the ideal start
  // of the next tick (ideal + period, plus the slots missed).
  int64_t runTick(int64_t ideal_start_ns);

  // Index of the next tick (ticks run so far).
  uint64_t tickIndex() const { return tick_; }
  int64_t periodNs() const { return cfg_.period_ns; }
  int stageCount() const { return n_; }
  const StageDef& stage(int i) const { return stages_[i].def; }
  // Whether stage i ran in the last tick, and its duration then.
  bool ranLastTick(int i) const { return stages_[i].ran_last; }
  int64_t lastDuration(int i) const { return stages_[i].work.last_ns; }
  int findStage(const char* name) const;

  // Lock-free snapshots, any thread.
  void readStage(int i, StageStats& out) const { stages_[i].cell.read(out); }
  void readTick(TickStats& out) const { tick_cell_.read(out); }
  // Control thread only: the writer's own copy (no seqlock round trip).
  const StageStats& stageWork(int i) const { return stages_[i].work; }
  const TickStats& tickWork() const { return tick_work_; }

  // Restarts the K counters (e.g. after leaving the safe state).
  void clearConsecutive();

 private:
  struct Slot {
    StageDef def{};
    void* ctx = nullptr;
    StageStats work;
    SeqlockCell<StageStats> cell;
    bool ran_last = false;
  };

  void record(Slot& s, int64_t dur);

  platform::Clock& clock_;
  SchedulerConfig cfg_;
  Slot stages_[kMaxStages];
  int n_ = 0;
  uint64_t tick_ = 0;
  TickStats tick_work_;
  SeqlockCell<TickStats> tick_cell_;
};

}  // namespace omnileap::fw
