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
