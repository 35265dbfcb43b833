#include "hil/closed_loop/draw_trial.hpp"

namespace omnileap::hil {

jump::JumpCommand drawCommand(const RobotDraw& d) { return {d.direction_rad, d.distance_m, d.yaw_rad}; }

JumpResult runDrawTrial(ClosedLoop& loop, const RobotDraw& d, const JumpTrialParams& p) {
  loop.resetStanding();
  for (int i = 0; i < kSettleTicks; ++i) loop.step();
  return runJumpTrial(loop, drawCommand(d), p);
}

}  // namespace omnileap::hil
