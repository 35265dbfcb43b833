#include "timing_run.hpp"

#include <cstdio>

#include "firmware/runtime/describe.hpp"
#include "firmware/runtime/rt_env.hpp"
#include "omnileap_config.hpp"
#include "platform/realtime.hpp"
#include "timing_report.hpp"
#include "verdict_report.hpp"

namespace omnileap::fwsim {

namespace {
// Pause 1 ms after every run of this length: 90 % of the RT bandwidth
// (5.9 ms of loop per 1 ms pause with the default 950/1000 ms).
constexpr int64_t kPauseNs = 1000000;
}  // namespace

HostRun::HostRun(const SimOptions& o, Recorder& rec, bool paced, const CodeProfile* prof,
                 const hil::timing::PmuStatus* pmu)
    : o_(o),
      rec_(rec),
      prof_(prof),
      pmu_(pmu ? *pmu : hil::timing::PmuStatus{}),
      paced_(paced),
      bw_(platform::rtBandwidth()),
      breather_(platform::breatheRunNs(bw_, kPauseNs, 0.9), kPauseNs) {}

void HostRun::onControlStart(void* self, bool fifo) {
  auto* h = static_cast<HostRun*>(self);
  if (!h->paced_ && fifo && h->breather_.runNs() != 0) {
    h->rec_.breather = &h->breather_;
    h->breather_.start(platform::monotonicNs());
  }
}

bool HostRun::openOutputs(std::string& err) {
  if (o_.json.empty()) return true;
  if (json_.open(o_.json.c_str())) return true;
  err = json_.message();
  return false;
}

void HostRun::start(fwrt::ControlRun& run) {
  lost0_ = cpuLost(o_.run.cpu);
  if (o_.stress) stress_ = std::thread(busyLoop, &stress_stop_, fwrt::otherCpu(o_.run.cpu), &stress_cpu_);
  run.on_start = &HostRun::onControlStart;
  run.start_ctx = this;
}

void HostRun::watch(const fwrt::ControlRun& run, uint64_t ticks) {
  if (o_.timing <= 0) return;
  if (!o_.run.no_rt) platform::pinToCpu(fwrt::otherCpu(o_.run.cpu));
  if (ticks < 10000) return;
  uint64_t next = ticks / 10;
  const int64_t t_start = platform::monotonicNs();
  while (!run.done.load()) {
    platform::sleepUntil(platform::monotonicNs() + 100000000);
    const uint64_t p = rec_.progress.load(std::memory_order_relaxed);
    if (p >= next && !run.done.load()) {
      std::fprintf(stderr, "omnileap-fw-sim: --timing %3llu %% (%llu of %llu ticks, %.0f s)\n",
                   (unsigned long long)(p * 100 / ticks), (unsigned long long)p, (unsigned long long)ticks,
                   double(platform::monotonicNs() - t_start) * 1e-9);
      while (next <= p) next += ticks / 10;
    }
  }
}

void HostRun::finish(const fwrt::ControlRun& run) {
  lost1_ = cpuLost(o_.run.cpu);
  const bool timing = o_.timing > 0;
  if (!paced_ && timing) {
    if (run.fifo && rec_.breather)
      throttle_note_ = "RT throttling avoided: SCHED_FIFO, 1 ms pause after every " +
                       std::to_string(breather_.runNs() / 1000) + " us of loop (" +
                       std::to_string(breather_.pauses()) + " pauses, between ticks, outside the measurement; limit " +
                       (bw_.known ? std::to_string(bw_.runtime_us) + " of " + std::to_string(bw_.period_us) + " us"
                                  : std::string("unknown, kernel default assumed")) +
                       ")";
    else if (run.fifo)
      throttle_note_ = "RT throttling: none on this kernel (sched_rt_runtime_us = -1), no pauses";
    else
      throttle_note_ = "RT throttling: not applicable, SCHED_OTHER (no FIFO: see warnings), no pauses";
  } else if (timing) {
    throttle_note_ = std::string("RT throttling: not reached, the paced loop sleeps between ticks (") +
                     (run.fifo ? "SCHED_FIFO" : "SCHED_OTHER") + ")";
  }
  if (stress_.joinable()) {
    stress_stop_.store(true);
    stress_.join();
  }
}

int HostRun::report(const fw::FirmwareApp& a, const fwrt::ControlRun& run, const char* clock_name, int rc) {
  TimingReport r;
  r.config = config::kConfigName;
  r.mode = paced_ ? "paced at 1 kHz" : "back to back";
  r.clock = clock_name;
  r.stress = o_.stress;
  r.paced = paced_;
  r.ticks = run.ran;
  r.throttle = throttle_note_;
  const int cpu = o_.run.cpu, seen = run.control_cpu;
  r.placement = "control thread on CPU " + std::to_string(seen) +
                (run.pinned ? " (pinned to " + std::to_string(cpu) + ")" : " (NOT pinned)") + ", " +
                (run.fifo ? "SCHED_FIFO " + std::to_string(run.priority) : std::string("SCHED_OTHER")) +
                (o_.stress ? "; --stress busy thread on CPU " + std::to_string(stress_cpu_.load()) : std::string("")) +
                (o_.stress && stress_cpu_.load() == seen ? " (SAME CORE: not what --stress means)" : "");
  r.involuntary_switches = run.involuntary_switches;
  if (lost0_.steal_ms >= 0 && lost1_.steal_ms >= 0) {
    r.steal_ms = lost1_.steal_ms - lost0_.steal_ms;
    r.irq_ms = lost1_.irq_ms - lost0_.irq_ms;
  }
  r.jumps_issued = a.jumpsIssued();
  r.restarts = a.restarts();
  rec_.fillReport(r);  // stages, tick, probe, wake-up, jitter, model, by phase
  fillVerdict(r, rec_, prof_, pmu_, config::kTiming.period_ns);
  r.jumps_landed = a.jumpsLanded();  // landed for real (estimator and phase), not LANDING entries
  r.safe = a.supervisor().safe();
  char why[fwrt::kDescribeCap];
  if (r.safe) r.safe_cause = fwrt::describeSafe(a, why, sizeof why);
  for (int i = 0; i < run.warnings.size; ++i) r.warnings.push_back(run.warnings.text[i]);
  printReport(r);
  if (json_.isOpen()) {
    writeJson(r, json_.stream());
    if (!json_.commit()) {
      std::fprintf(stderr, "omnileap-fw-sim: %s\n", json_.message());
      return 1;
    }
  }
  // A run shorter than the start-up sequence (~2.3 s on the model) is not a
  // failure, but the controller stages were never measured doing work.
  if (a.mode() == fw::AppMode::kStartup)
    std::printf("note: still in start-up after %llu ticks: estimate/plan/control never ran their controllers\n",
                (unsigned long long)run.ran);
  if (a.mode() == fw::AppMode::kFailed) return 1;
  if (r.v.measured) {
    if (r.v.exit_code != 0)
      std::fprintf(stderr, "omnileap-fw-sim: verdict %s (exit %d)\n", r.v.verdict.c_str(), r.v.exit_code);
    return r.v.exit_code != 0 ? r.v.exit_code : rc;
  }
  const auto over = overBudget(r);
  if (!over.empty()) {
    std::string names;
    for (const auto& n : over) names += (names.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "omnileap-fw-sim: over budget: %s\n", names.c_str());
    return 3;
  }
  return rc;
}

}  // namespace omnileap::fwsim
