// Keeping a back-to-back SCHED_FIFO loop clear of the kernel's RT throttling.
//
// Linux lets real-time threads use at most sched_rt_runtime_us of every
// sched_rt_period_us (default 950000 of 1000000): a FIFO thread that never
// sleeps is stopped for the remaining ~50 ms of each second. That stall is
// the kernel's, not the firmware's, and would show up as a 50 ms "stage".
// A paced 1 kHz loop sleeps most of each tick and never gets near the limit;
// a back-to-back timing run has to pause on purpose. RtBreather decides
// when: after `run_ns` of running, a pause of `pause_ns`, taken by the caller
// between two ticks (outside every measurement). Pure arithmetic on times
// passed in (tested with a fake clock); rtBandwidth() reads the limit.
#pragma once

#include <cstdint>

namespace omnileap::platform {

struct RtBandwidth {
  bool known = false;     // both /proc files read
  bool unlimited = false; // sched_rt_runtime_us == -1: no throttling
  int64_t runtime_us = 0;
  int64_t period_us = 0;
};
// /proc/sys/kernel/sched_rt_{runtime,period}_us.
RtBandwidth rtBandwidth();

// Longest run (ns) between pauses of pause_ns that keeps the duty cycle at
// `fraction` (0..1) of what the bandwidth allows: run/(run+pause) =
// fraction * runtime/period. 0 = no pause needed (unlimited, or the limit
// is the whole period); -1 = no run fits (runtime 0: FIFO cannot run at all).
inline int64_t breatheRunNs(const RtBandwidth& bw, int64_t pause_ns, double fraction) {
  if (!bw.known) return breatheRunNs(RtBandwidth{true, false, 950000, 1000000}, pause_ns, fraction);
  if (bw.unlimited || bw.runtime_us >= bw.period_us) return 0;
  if (bw.runtime_us <= 0 || bw.period_us <= 0) return -1;
  const double duty = fraction * double(bw.runtime_us) / double(bw.period_us);
  if (duty <= 0.0 || duty >= 1.0) return -1;
  return int64_t(double(pause_ns) * duty / (1.0 - duty));
}

class RtBreather {
 public:
  // run_ns <= 0: never pause.
  RtBreather(int64_t run_ns, int64_t pause_ns) : run_ns_(run_ns), pause_ns_(pause_ns) {}
  void start(int64_t now_ns) { since_ = now_ns; }
  // Called between ticks. 0 = keep going; otherwise the absolute time to
  // sleep until (the run restarts from there).
  int64_t pauseUntil(int64_t now_ns) {
    if (run_ns_ <= 0 || now_ns - since_ < run_ns_) return 0;
    since_ = now_ns + pause_ns_;
    ++pauses_;
    return since_;
  }
  int64_t pauses() const { return pauses_; }
  int64_t runNs() const { return run_ns_; }
  int64_t pauseNs() const { return pause_ns_; }

 private:
  int64_t run_ns_, pause_ns_;
  int64_t since_ = 0;
  int64_t pauses_ = 0;
};

}  // namespace omnileap::platform
