// The jump plans omnileap-sim and omnileap-mujoco share, so the two engines
// run the same commands row by row: the eight directions, the consecutive
// cycle, the reach check of a command and the sweep's seeded draws.
#pragma once

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "control/jump/jump_command.hpp"

namespace omnileap::simtool {

struct Dir {
  const char* name;
  double deg;
};
inline constexpr Dir kEight[8] = {{"front", 0},        {"back", 180},        {"left", 90},       {"right", -90},
                                  {"front-left", 45},  {"front-right", -45}, {"rear-left", 135}, {"rear-right", -135}};
// --sequence consecutive cycles front, left, back, right (indices into kEight).
inline constexpr int kConsecutiveCycle[4] = {0, 2, 1, 3};

// Empty when the command passes jump::validateJumpCommand (the rule
// omnileap-fw's --program applies too: finite, inside Table I's reach in its
// direction, yaw inside the reachable yaw); else the reason.
inline std::string reachError(double deg, double dist, double yaw_deg) {
  char why[jump::kJumpCheckCap];
  if (jump::validateJumpCommand({deg * (M_PI / 180.0), dist, yaw_deg * (M_PI / 180.0)}, why, sizeof why)) return "";
  return why;
}

// The sweep's k-th command of a seeded draw sequence: direction uniform in
// [-180, 180) deg, distance uniform in [0.1, 1] x the reach, no yaw.
class SweepDraws {
 public:
  explicit SweepDraws(unsigned seed) : rng_(seed) {}
  void next(double& deg, double& dist) {
    deg = ang_(rng_);
    const double reach = jump::mapJumpCommand({deg * M_PI / 180, 0.0, 0.0}).reach_m;
    dist = (0.1 + 0.9 * u_(rng_)) * reach;
  }

 private:
  std::mt19937 rng_;
  std::uniform_real_distribution<double> ang_{-180, 180}, u_{0.0, 1.0};
};

}  // namespace omnileap::simtool
