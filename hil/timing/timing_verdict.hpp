// The verdict of a worst-case timing check: does the code fit its budgets,
// and does the machine let it? Each overrun of a stage (run > budget) is
// attributed to the code or to the machine from what was measured around it:
//
//  - the code's worst case of the stage in instructions (callgrind, every run
//    of the stage counted separately; instruction counts do not depend on
//    preemption), turned into time at the instruction rate measured live;
//  - where the PMU exists, the instructions the stage really executed in that
//    run (perf_event_open), which may show the code doing more than its
//    profiled worst case;
//  - the machine's floor in the same tick: a fixed-work probe and the wake-up
//    latency of clock_nanosleep, each "stalled" above its threshold.
//
// Rule of one overrun (attribute()):
//   code    when the stage's own work at that moment does not fit: with a live
//           count, live instructions above the profiled worst case, or live
//           instructions at the measured rate above the budget; without one,
//           the profiled worst case at the measured rate above the budget
//           (the code alone could have taken the whole run);
//   machine otherwise: the code's share cannot reach the budget, so the time
//           above it is the machine's. The probe and wake-up flags say whether
//           the machine's stall was also seen outside the stage in that tick.
// Verdict (verdictOf()): code_over when a stage's worst case does not fit its
// budget, the worst tick does not fit the period, or any overrun is the
// code's; machine_limited when the code fits but there were overruns or
// missed ticks (all the machine's); code_fits otherwise.
//
// Pure functions on plain values (no heap, no clock): unit-tested with
// synthetic samples.
#pragma once

#include <cstdint>

namespace omnileap::hil::timing {

enum class Verdict : uint8_t { kCodeFits, kMachineLimited, kCodeOver };
enum class Cause : uint8_t { kCode, kMachine };

// Exit statuses of a timing check with a verdict (omnileap-fw-sim --timing
// with --code-instr): 0 code fits and the machine let it, 1 the code does
// not fit, 5 the code fits but the machine does not.
inline constexpr int kExitCodeFits = 0;
inline constexpr int kExitCodeOver = 1;
inline constexpr int kExitMachineLimited = 5;

// The code's worst case of one stage and the rate that turns it into time.
struct StageCode {
  int64_t budget_ns = 0;
  int64_t worst_instructions = -1;  // -1: not profiled
  double ns_per_instruction = 0.0;  // measured live; 0: unknown
  bool known() const { return worst_instructions >= 0 && ns_per_instruction > 0.0; }
  // The worst case in ns at the measured rate (-1 when not known).
  int64_t worstNs() const;
  bool fits() const { return known() && worstNs() <= budget_ns; }
};

// Above these a probe or a wake-up counts as a stall of the machine.
struct MachineThresholds {
  int64_t probe_ns = 0;
  int64_t wake_ns = 0;
};
// Thresholds from the medians of the run: 4x the median, and at least the
// median + 10 us (a stall is a preemption, not a slower cache line).
MachineThresholds thresholdsFromMedians(int64_t probe_median_ns, int64_t wake_median_ns);

// One overrun and the machine's floor measured in the same tick.
struct OverrunSample {
  int stage = 0;
  uint64_t tick = 0;
  int64_t run_ns = 0;
  int64_t live_instructions = -1;  // -1: no PMU
  int64_t probe_ns = -1;           // -1: not measured in this tick
  int64_t wake_ns = -1;
};

struct Attribution {
  Cause cause = Cause::kMachine;
  bool probe_stalled = false;
  bool wake_stalled = false;
  bool above_profile = false;  // live instructions above the profiled worst case
  int64_t code_ns = -1;        // the code's share as counted (live) or bounded (profile), ns
};

// Needs code.known().
Attribution attribute(const StageCode& code, const MachineThresholds& m, const OverrunSample& s);

struct VerdictInput {
  const StageCode* stages = nullptr;
  int n_stages = 0;
  int64_t tick_worst_ns = -1;  // the code's worst tick at the measured rate
  int64_t period_ns = 1000000;
  uint64_t code_overruns = 0;
  uint64_t machine_overruns = 0;
  uint64_t missed_ticks = 0;
};
Verdict verdictOf(const VerdictInput& in);
int exitCodeOf(Verdict v);
const char* verdictName(Verdict v);  // "code_fits", "machine_limited", "code_over"
const char* causeName(Cause c);      // "code", "machine"

}  // namespace omnileap::hil::timing
