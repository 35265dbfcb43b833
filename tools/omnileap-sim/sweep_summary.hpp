// The summary lines of omnileap-sim --sweep: success rate, landing error
// statistics, peak torque against the limits, safe-state count, lift-off
// velocity error and the draws that failed.
#pragma once

#include <vector>

#include "jump_report.hpp"

namespace omnileap::simtool {

// Nearest-rank percentile of an ascending vector (p in (0, 1]); 0 if empty.
double percentile(const std::vector<double>& sorted, double p);
// seed: printed with the failed draws' --replay-draw hint when randomized.
void printSweepSummary(const std::vector<NamedResult>& plan, bool randomized, unsigned long long seed);
// The drawn plant in a few lines (--replay-draw; the JSON has every field).
void printDraw(const hil::RobotDraw& d);

}  // namespace omnileap::simtool
