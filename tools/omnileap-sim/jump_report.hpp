// Per-jump reports of omnileap-sim: the terminal table and the JSON array.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "hil/closed_loop/jump_trial.hpp"
#include "hil/closed_loop/robot_draw.hpp"

namespace omnileap::simtool {

struct NamedResult {
  std::string direction;   // "front", ... or the angle in degrees
  double direction_deg = 0;
  hil::JumpResult r;
  bool has_draw = false;   // a randomised plant (--randomize, --replay-draw)
  hil::RobotDraw draw;
};

// The per-jump table, a note on its fric_marg column, then printSuccessLine.
void printTable(const std::vector<NamedResult>& results);
// "N of M jumps succeeded" (also printed under --quiet).
void printSuccessLine(const std::vector<NamedResult>& results);
// The JSON array, one object per jump; a NaN or Inf value is written as
// null (JSON has no NaN). Errors are the caller's stream's (OutputFile).
void writeJson(FILE* f, const std::vector<NamedResult>& results);
// Landing displacement error relative to the commanded distance.
double relativeError(const hil::JumpResult& r);

}  // namespace omnileap::simtool
