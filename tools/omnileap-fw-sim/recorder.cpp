#include "recorder.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <new>

#include "firmware/runtime/describe.hpp"
#include "platform/realtime.hpp"

namespace omnileap::fwsim {

namespace {
// A fixed piece of arithmetic (~1 us) timed after every tick, outside the
// firmware: it does the same work every time, so its spikes are the
// machine's (VM preemption, interrupts), not the code's. Reported as `probe`.
__attribute__((noinline)) double probeWork(double x) {
  for (int i = 0; i < 400; ++i) x = x * 0.999999 + 1e-9;
  return x;
}
volatile double g_probe_sink = 1.0;
// Mean of the samples <= cut (the tail of the machine's stalls left out).
int64_t trimmedMean(const std::vector<int64_t>& v, int64_t cut) {
  double sum = 0;
  size_t n = 0;
  for (int64_t x : v)
    if (x <= cut) {
      sum += double(x);
      ++n;
    }
  return n ? int64_t(sum / double(n) + 0.5) : 0;
}
// The wake-up probe sleeps this long (absolute deadline, CLOCK_MONOTONIC):
// short enough to fit between two ticks, long enough to leave the CPU.
constexpr int64_t kWakeSleepNs = 20000;
}  // namespace

uint64_t Recorder::setUp(const SimOptions& o, const fw::JumpProgram& program, fw::FirmwareApp* a, SimRig* r,
                         platform::Clock* c, std::atomic<bool>* stop_flag) {
  app = a;
  emu = &r->emu;
  clock = c;
  program_size = program.size;
  stop = stop_flag;
  if (o.timing > 0) {
    record = true;
    restart_on_safe = true;
    rig = r;
    reserve(size_t(o.timing));
    return uint64_t(o.timing);
  }
  if (o.run.ticks > 0) return uint64_t(o.run.ticks);
  if (program.size > 0 && !program.repeat) {
    stop_after_done_ticks = 1500;
    return 0;
  }
  return program.size == 0 ? 3000 : 0;
}

void Recorder::reserve(size_t n) {
  // All samples are reserved before the run (no allocation while it
  // measures); a count too large for this machine is a message, not an abort.
  try {
    for (auto& v : stage) v.reserve(n);
    tick.reserve(n);
    jitter.reserve(n);
    model.reserve(n);
    probe.reserve(n);
    wake.reserve(n);
    overruns.reserve(std::min(n, kMaxOverrunSamples));
  } catch (const std::bad_alloc&) {
    const double mb = double(n) * double(sizeof(int64_t)) * double(std::size(stage) + 5) / 1e6;
    std::fprintf(stderr, "omnileap-fw-sim: --timing %zu: cannot reserve %.0f MB for the per-tick samples; use fewer ticks\n",
                 n, mb);
    std::exit(1);
  }
}

void Recorder::hook(void* p) {
  auto* r = static_cast<Recorder*>(p);
  if (r->record) {
    const fw::Scheduler& s = r->app->scheduler();
    const int64_t k = int64_t(r->tick.size());  // this tick's index in the measurement
    // Live counts: read 0 is the tick's start, read j+1 the end of the j-th stage that ran.
    int64_t live[fw::kNumStages];
    int ran = 0;
    for (int i = 0; i < s.stageCount(); ++i) {
      live[i] = -1;
      ran += s.ranLastTick(i) ? 1 : 0;
    }
    if (r->counting && r->counting->counting()) {
      if (r->counting->reads() == ran + 1) {
        int j = 0;
        for (int i = 0; i < s.stageCount(); ++i)
          if (s.ranLastTick(i)) {
            const int64_t a = r->counting->readAt(j), b = r->counting->readAt(j + 1);
            if (a >= 0 && b >= a) live[i] = b - a;
            ++j;
          }
      } else {
        ++r->live_mismatch;
      }
      r->counting->restart();
    }
    int over[fw::kNumStages];
    int n_over = 0;
    for (int i = 0; i < s.stageCount(); ++i)
      if (s.ranLastTick(i)) {
        const int64_t d = s.lastDuration(i);
        r->stage[i].push_back(d);
        if (d > r->stage_max[i]) {
          r->stage_max[i] = d;
          r->stage_max_tick[i] = k;
        }
        if (live[i] >= 0) {
          ++r->live_runs[i];
          if (live[i] > r->live_max[i]) r->live_max[i] = live[i];
        }
        if (d > s.stage(i).budget_ns) over[n_over++] = i;
      }
    const int64_t td = s.tickWork().last_ns;
    r->tick.push_back(td);
    if (td > r->tick_max) {
      r->tick_max = td;
      r->tick_max_tick = k;
    }
    const int ph = int(r->app->controller().status().phase);
    if (r->app->mode() == fw::AppMode::kRun && ph >= 0 && ph < 6) {
      for (int c = 0; c < kCtrlStages; ++c)
        if (s.ranLastTick(fw::kStageEstimate + c))
          r->by_phase[c][ph].push_back(s.lastDuration(fw::kStageEstimate + c));
      if (ph != r->prev_phase) ++r->phase_entries[ph];
      r->prev_phase = ph;
    }
    const int64_t j = s.tickWork().last_jitter_ns;
    r->jitter.push_back(j < 0 ? -j : j);
    const int64_t p0 = r->clock->now_ns();
    g_probe_sink = probeWork(g_probe_sink);
    const int64_t pd = r->clock->now_ns() - p0;
    r->probe.push_back(pd);
    if (pd > r->probe_max) {
      r->probe_max = pd;
      r->probe_max_tick = k;
    }
    const int64_t w0 = platform::monotonicNs() + kWakeSleepNs;
    platform::sleepUntil(w0);
    const int64_t wl = platform::monotonicNs() - w0;
    r->wake.push_back(wl);
    for (int o = 0; o < n_over; ++o) {
      ++r->overrun_count;
      const int i = over[o];
      if (r->overruns.size() < kMaxOverrunSamples)
        r->overruns.push_back(Overrun{i, uint64_t(k), s.lastDuration(i), live[i], pd, wl});
    }
    r->progress.store(uint64_t(k + 1), std::memory_order_relaxed);
  }
  // --timing: a fall must not end the measurement of the jump phases:
  // put the model back on its feet and hand over again (counted). Before the
  // model step, so the replies the firmware reads next are of the new pose.
  if (r->restart_on_safe && r->app->supervisor().safe() && r->rig) {
    if (r->safe_log.size() < 20) {
      char why[fwrt::kDescribeCap];
      r->safe_log.push_back(fwrt::describeSafe(*r->app, why, sizeof why));
    }
    r->rig->sim.resetStanding();
    r->app->restart();
  }
  if (r->emu) {
    if (r->drill) r->drill->beforeModelTick(*r->emu, *r->app);
    const int64_t t0 = r->clock->now_ns();
    r->emu->tick(1e-3);
    if (r->record) r->model.push_back(r->clock->now_ns() - t0);
  }
  // Back to back under SCHED_FIFO the loop would use the CPU 100 % and hit
  // the kernel's RT throttling (sched_rt_runtime_us: 950 ms per 1 s), a
  // ~50 ms stall that is not the firmware's. The breather pauses 1 ms
  // between two ticks often enough to stay well under it (outside every
  // measurement: the next tick's stages are timed from their own start).
  if (r->breather) {
    const int64_t until = r->breather->pauseUntil(platform::monotonicNs());
    if (until) platform::sleepUntil(until);
  }
  if (r->stop_after_done_ticks >= 0) {
    const bool done = r->app->jumpsIssued() >= r->program_size &&
                      r->app->controller().status().phase == jump::Phase::kStand;
    r->done_ticks = done ? r->done_ticks + 1 : 0;
    const bool end = r->done_ticks >= r->stop_after_done_ticks || r->app->mode() == fw::AppMode::kFailed ||
                     r->app->supervisor().safe();
    if (end && r->stop) r->stop->store(true);
  }
}

void Recorder::fillReport(TimingReport& r) {
  const fw::Scheduler& s = app->scheduler();
  for (int i = 0; i < s.stageCount(); ++i) {
    StageReport sr;
    sr.name = s.stage(i).name;
    sr.budget_ns = s.stage(i).budget_ns;
    sr.optional = s.stage(i).skippable();
    fw::StageStats ss;
    s.readStage(i, ss);
    sr.overruns = ss.overruns;
    sr.skipped = ss.skipped;
    sr.max_tick = stage_max_tick[i];
    sr.s = summarize(stage[i], &sr.hist);
    sr.trimmed_mean_ns = trimmedMean(stage[i], sr.s.p99);
    if (live_runs[i] > 0) sr.live_max_instructions = live_max[i];
    r.stages.push_back(sr);
  }
  r.tick = summarize(tick, &r.tick_hist);
  r.tick_trimmed_mean_ns = trimmedMean(tick, r.tick.p99);
  r.wake = summarize(wake);
  r.v.live_mismatch = live_mismatch;
  r.tick_max_tick = tick_max_tick;
  r.probe = summarize(probe, &r.probe_hist);
  r.probe_max_tick = probe_max_tick;
  fw::TickStats ts;
  s.readTick(ts);
  r.missed = ts.missed;
  if (r.paced) {
    r.jitter = summarize(jitter);
    r.jitter_max_ns = r.jitter.max;
  }
  r.model = summarize(model);
  r.safe_log = safe_log;
  r.jumps_landed = phase_entries[int(jump::Phase::kLanding)];
  for (int ph = 0; ph < 6; ++ph) {
    PhaseReport pr;
    pr.name = jump::toString(jump::Phase(ph));
    pr.entries = phase_entries[ph];
    for (int c = 0; c < kCtrlStages; ++c) pr.s[c] = summarize(by_phase[c][ph]);
    r.control_phases.push_back(pr);
  }
}

}  // namespace omnileap::fwsim
