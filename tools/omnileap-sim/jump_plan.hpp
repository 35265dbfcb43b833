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

// Empty when the command is inside Table I's reach in its direction and its
// yaw inside the reachable yaw; else the message (value and allowed range).
inline std::string reachError(double deg, double dist, double yaw_deg) {
  const jump::TakeoffTarget t = jump::mapJumpCommand({deg * M_PI / 180, 0.0, 0.0});
  char b[200];
  if (dist < 0) return "distance must be >= 0";
  if (dist > t.reach_m + 1e-12) {
    std::snprintf(b, sizeof b, "%.3f m at %.1f deg is beyond Table I's reach in that direction (%.3f m)", dist, deg,
                  t.reach_m);
    return b;
  }
  if (std::abs(yaw_deg) * M_PI / 180 > t.max_yaw + 1e-12) {
    std::snprintf(b, sizeof b, "yaw %.1f deg is beyond the reachable %.1f deg", yaw_deg, t.max_yaw * 180 / M_PI);
    return b;
  }
  return "";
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
