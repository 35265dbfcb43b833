#include "recorder.hpp"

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
  } catch (const std::bad_alloc&) {
    const double mb = double(n) * double(sizeof(int64_t)) * double(std::size(stage) + 4) / 1e6;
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
    for (int i = 0; i < s.stageCount(); ++i)
      if (s.ranLastTick(i)) {
        const int64_t d = s.lastDuration(i);
        r->stage[i].push_back(d);
        if (d > r->stage_max[i]) {
          r->stage_max[i] = d;
          r->stage_max_tick[i] = k;
        }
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
    r.stages.push_back(sr);
  }
  r.tick = summarize(tick, &r.tick_hist);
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
