#include "firmware/scheduler/scheduler.hpp"

#include <cstring>

namespace omnileap::fw {

Scheduler::Scheduler(platform::Clock& clock, const SchedulerConfig& cfg) : clock_(clock), cfg_(cfg) {
  if (cfg_.period_ns <= 0) cfg_.period_ns = 1000000;
}

bool Scheduler::addStage(const StageDef& def, void* ctx) {
  if (n_ >= kMaxStages || def.fn == nullptr || def.rate_div < 1 || def.phase >= def.rate_div || def.budget_ns <= 0)
    return false;
  Slot& s = stages_[n_++];
  s.def = def;
  s.ctx = ctx;
  s.work = StageStats{};
  s.cell.write(s.work);
  return true;
}

int Scheduler::findStage(const char* name) const {
  for (int i = 0; i < n_; ++i)
    if (std::strcmp(stages_[i].def.name, name) == 0) return i;
  return -1;
}

void Scheduler::clearConsecutive() {
  for (int i = 0; i < n_; ++i) {
    stages_[i].work.consecutive_overruns = 0;
    stages_[i].cell.write(stages_[i].work);
  }
}

void Scheduler::record(Slot& s, int64_t dur) {
  StageStats& w = s.work;
  if (w.count == 0 || dur < w.min_ns) w.min_ns = dur;
  if (w.count == 0 || dur > w.max_ns) w.max_ns = dur;
  ++w.count;
  w.last_ns = dur;
  w.sum_ns += dur;
  ++w.hist[histBucket(dur)];
}

int64_t Scheduler::runTick(int64_t ideal_start_ns) {
  int64_t t = clock_.now_ns();
  const int64_t start = t;
  const int64_t jitter = start - ideal_start_ns;
  bool skip_rest = false;

  for (int i = 0; i < n_; ++i) {
    Slot& s = stages_[i];
    s.ran_last = false;
    if (tick_ % s.def.rate_div != s.def.phase) continue;
    if (skip_rest && s.def.skippable()) {
      ++s.work.skipped;
      s.cell.write(s.work);
      continue;
    }
    s.def.fn(s.ctx);
    const int64_t end = clock_.now_ns();
    const int64_t dur = end - t;
    t = end;
    s.ran_last = true;
    record(s, dur);
    if (dur > s.def.budget_ns) {
      ++s.work.overruns;
      ++s.work.consecutive_overruns;
      skip_rest = true;
      if (s.def.policy == OverrunPolicy::kRequired && s.work.consecutive_overruns == cfg_.max_consecutive_overruns) {
        ++tick_work_.safe_state_entries;
        if (cfg_.on_safe_state) cfg_.on_safe_state(cfg_.safe_ctx, i);
      }
    } else {
      s.work.consecutive_overruns = 0;
    }
    s.cell.write(s.work);
  }

  TickStats& k = tick_work_;
  const int64_t dur = t - start;
  if (k.ticks == 0 || jitter > k.max_jitter_ns) k.max_jitter_ns = jitter;
  if (k.ticks == 0 || jitter < k.min_jitter_ns) k.min_jitter_ns = jitter;
  if (dur > k.max_ns) k.max_ns = dur;
  ++k.ticks;
  k.last_ns = dur;
  k.last_jitter_ns = jitter;
  ++k.jitter_hist[histBucket(jitter < 0 ? -jitter : jitter)];
  int64_t late_slots = jitter >= cfg_.period_ns ? jitter / cfg_.period_ns : 0;
  k.missed += uint64_t(late_slots);
  tick_cell_.write(k);
  ++tick_;
  return ideal_start_ns + (1 + late_slots) * cfg_.period_ns;
}

}  // namespace omnileap::fw
