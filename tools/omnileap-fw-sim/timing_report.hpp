// --timing: per-stage samples recorded after every tick (outside the stage
// measurements), reduced to min / median / p99 / p99.9 / max, printed as a
// table and written as JSON.
#pragma once

#include <cstdio>

#include <cstdint>
#include <string>
#include <vector>

namespace omnileap::fwsim {

struct Summary {
  size_t n = 0;
  int64_t min = 0, median = 0, p99 = 0, p999 = 0, max = 0;
};

// Latency histogram on fixed log-spaced edges, 4 per octave from 100 ns:
// bin i counts samples in [histEdge(i-1), histEdge(i)) (histEdge(-1) = 0);
// the last bin (kHistBins - 1) counts everything >= histEdge(kHistBins - 2).
inline constexpr int kHistBins = 58;  // upper edges 100 ns ... ~1.6 ms, + overflow
int64_t histEdge(int i);
struct Histogram {
  uint64_t count[kHistBins] = {};
};
int histBin(int64_t ns);

// Nearest-rank quantiles of v (sorted in place); the histogram too if given.
Summary summarize(std::vector<int64_t>& v, Histogram* h = nullptr);

struct StageReport {
  std::string name;
  int64_t budget_ns = 0;
  bool optional = false;
  uint64_t overruns = 0;
  uint64_t skipped = 0;
  int64_t max_tick = 0;   // measured tick (0-based) where the max happened
  Summary s;
  Histogram hist;
  int64_t trimmed_mean_ns = 0;  // mean of the runs <= p99 (the machine's stalls left out)
  // The code's worst case (--code-instr): profiled instructions, the rate
  // measured in this run (trimmed mean ns / profiled mean instructions) and
  // the worst case in ns at that rate; -1 / 0 when not profiled.
  int64_t code_worst_instructions = -1;
  double code_mean_instructions = 0;
  double ns_per_instruction = 0;
  int64_t code_worst_ns = -1;
  int64_t live_max_instructions = -1;  // PMU: the most this stage retired in one run
  uint64_t overruns_code = 0, overruns_machine = 0;
};

// One overrun and its attribution (verdict_report.hpp).
struct OverrunReport {
  std::string stage, cause;
  uint64_t tick = 0;
  int64_t run_ns = 0, budget_ns = 0, code_ns = -1, live_instructions = -1, probe_ns = -1, wake_ns = -1;
  bool probe_stalled = false, wake_stalled = false, above_profile = false;
};

// The three answers: does the code fit, does the machine let it, the margin.
struct VerdictReport {
  bool measured = false;      // --code-instr given and read
  std::string verdict = "unmeasured";
  int exit_code = 0;
  std::string profile;        // the --code-instr file
  bool pmu = false;
  std::string pmu_note;       // why there are no live counts, or that there are
  uint64_t live_mismatch = 0;
  int64_t tick_code_worst_instructions = -1;
  double tick_ns_per_instruction = 0;
  int64_t tick_code_worst_ns = -1;
  int64_t probe_threshold_ns = 0, wake_threshold_ns = 0;
  uint64_t overruns = 0, overruns_code = 0, overruns_machine = 0;
  uint64_t overruns_probe_stalled = 0, overruns_wake_stalled = 0;
  std::vector<OverrunReport> first;  // the first overruns, attributed (JSON)
};

struct PhaseReport {
  std::string name;
  int entries = 0;
  Summary s[3];   // estimate, plan, control stage cost in this phase
};

struct TimingReport {
  std::string config, mode, clock;
  bool stress = false;
  bool paced = false;
  uint64_t ticks = 0;
  std::vector<StageReport> stages;
  Summary tick;            // tick duration (first stage start to last stage end)
  int64_t tick_max_tick = 0;
  Histogram tick_hist;
  Summary wake;            // clock_nanosleep wake-up lateness after every tick (same thread)
  int64_t tick_trimmed_mean_ns = 0;
  VerdictReport v;
  Summary probe;           // fixed ~1 us of arithmetic after every tick: the machine's own spikes
  int64_t probe_max_tick = 0;
  Histogram probe_hist;
  std::string placement;   // where the control / stress threads actually ran, and the policy
  std::string throttle;    // how RT throttling was avoided (or why it does not apply)
  long involuntary_switches = -1;  // of the control thread during the run (getrusage)
  double steal_ms = -1, irq_ms = -1;  // /proc/stat of the control CPU during the run
  Summary jitter;          // |actual - ideal start| (paced); 0 back to back
  int64_t jitter_max_ns = 0;
  uint64_t missed = 0;
  Summary model;           // the built-in model's step (not a firmware stage)
  int jumps_issued = 0, jumps_landed = 0, restarts = 0;
  bool safe = false;
  std::string safe_cause;
  std::vector<PhaseReport> control_phases;
  std::vector<std::string> warnings;
  std::vector<std::string> safe_log;  // why each restart was needed
};

void printReport(const TimingReport& r);
// The report as JSON into f (the caller's platform::OutputFile checks the writes).
void writeJson(const TimingReport& r, FILE* f);
// Names of the stages whose max exceeded the budget.
std::vector<std::string> overBudget(const TimingReport& r);

}  // namespace omnileap::fwsim
