#include "hil/timing/timing_verdict.hpp"

namespace omnileap::hil::timing {

int64_t StageCode::worstNs() const {
  if (!known()) return -1;
  return int64_t(double(worst_instructions) * ns_per_instruction + 0.5);
}

MachineThresholds thresholdsFromMedians(int64_t probe_median_ns, int64_t wake_median_ns) {
  auto th = [](int64_t med) {
    const int64_t a = 4 * med, b = med + 10000;
    return a > b ? a : b;
  };
  return MachineThresholds{th(probe_median_ns), th(wake_median_ns)};
}

Attribution attribute(const StageCode& code, const MachineThresholds& m, const OverrunSample& s) {
  Attribution a;
  a.probe_stalled = s.probe_ns >= 0 && s.probe_ns > m.probe_ns;
  a.wake_stalled = s.wake_ns >= 0 && s.wake_ns > m.wake_ns;
  if (s.live_instructions >= 0) {
    a.above_profile = s.live_instructions > code.worst_instructions;
    a.code_ns = int64_t(double(s.live_instructions) * code.ns_per_instruction + 0.5);
    a.cause = (a.above_profile || a.code_ns > code.budget_ns) ? Cause::kCode : Cause::kMachine;
  } else {
    a.code_ns = code.worstNs();
    a.cause = a.code_ns > code.budget_ns ? Cause::kCode : Cause::kMachine;
  }
  return a;
}

Verdict verdictOf(const VerdictInput& in) {
  bool fits = in.n_stages > 0 && in.tick_worst_ns >= 0 && in.tick_worst_ns <= in.period_ns;
  for (int i = 0; i < in.n_stages; ++i)
    if (!in.stages[i].fits()) fits = false;
  if (!fits || in.code_overruns > 0) return Verdict::kCodeOver;
  if (in.machine_overruns > 0 || in.missed_ticks > 0) return Verdict::kMachineLimited;
  return Verdict::kCodeFits;
}

int exitCodeOf(Verdict v) {
  switch (v) {
    case Verdict::kCodeFits: return kExitCodeFits;
    case Verdict::kMachineLimited: return kExitMachineLimited;
    case Verdict::kCodeOver: return kExitCodeOver;
  }
  return kExitCodeOver;
}

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::kCodeFits: return "code_fits";
    case Verdict::kMachineLimited: return "machine_limited";
    case Verdict::kCodeOver: return "code_over";
  }
  return "code_over";
}

const char* causeName(Cause c) { return c == Cause::kCode ? "code" : "machine"; }

}  // namespace omnileap::hil::timing
