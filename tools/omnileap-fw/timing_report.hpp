// --timing: per-stage samples recorded after every tick (outside the stage
// measurements), reduced to min / median / p99 / p99.9 / max, printed as a
// table and written as JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace omnileap::fwtool {

struct Summary {
  size_t n = 0;
  int64_t min = 0, median = 0, p99 = 0, p999 = 0, max = 0;
};
// Nearest-rank quantiles of v (sorted in place).
Summary summarize(std::vector<int64_t>& v);

struct StageReport {
  std::string name;
  int64_t budget_ns = 0;
  bool optional = false;
  uint64_t overruns = 0;
  uint64_t skipped = 0;
  Summary s;
};

struct PhaseReport {
  std::string name;
  int entries = 0;
  Summary s;   // control stage cost in this phase
};

struct TimingReport {
  std::string config, mode, clock;
  bool stress = false;
  bool paced = false;
  uint64_t ticks = 0;
  std::vector<StageReport> stages;
  Summary tick;            // tick duration (first stage start to last stage end)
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
bool writeJson(const TimingReport& r, const std::string& path, std::string& err);
// Names of the stages whose max exceeded the budget.
std::vector<std::string> overBudget(const TimingReport& r);

}  // namespace omnileap::fwtool
