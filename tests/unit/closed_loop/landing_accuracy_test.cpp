// Issue 3's acceptance on the built-in model: where the robot comes to rest
// after a jump, and the torque every command asks for.
//
// The landing error is measured from the model's truth (body origin at rest,
// world frame, relative to the start) against the command; the directions
// and distances here include ones the lateral calibration
// (kJump.lateral_slip_compensation, fitted at 0.15 m left and front-left)
// was not fitted on: 0.10 and 0.20 m, the rear diagonals, right and back.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/closed_loop/jump_trial.hpp"

using namespace omnileap;

namespace {
hil::ClosedLoop& freshLoop() {
  static hil::ClosedLoop loop;
  loop.resetStanding();
  for (int i = 0; i < 200; ++i) loop.step();
  return loop;
}

struct Case {
  double deg, dist;
};

double relativeError(const hil::JumpResult& r) {
  return (r.achieved.head<2>() - r.commanded.head<2>()).norm() / r.commanded.head<2>().norm();
}
}  // namespace

TEST(LandingAccuracy, ErrorUnderTwentyPercentOfTheCommandedDistance) {
  const Case cases[] = {{0, 0.10}, {180, 0.20}, {-90, 0.10}, {90, 0.15}, {135, 0.20}, {-45, 0.20}, {-135, 0.10}};
  for (const Case& c : cases) {
    ASSERT_LE(c.dist, jump::reachAlong(c.deg * M_PI / 180, config::kJump.takeoff_vz));
    hil::ClosedLoop& loop = freshLoop();
    const hil::JumpResult r = hil::runJumpTrial(loop, {c.deg * M_PI / 180, c.dist, 0.0});
    ASSERT_TRUE(r.accepted);
    EXPECT_TRUE(r.success) << c.deg << " deg " << c.dist << " m";
    EXPECT_LT(relativeError(r), 0.20) << c.deg << " deg " << c.dist << " m: achieved " << r.achieved.x() << ", "
                                      << r.achieved.y();
    EXPECT_LT(r.pushoff_s, 0.5);
  }
}

TEST(LandingAccuracy, NoCommandedTorqueBeyondTheLimitOverAJump) {
  // The hardest landings of the eight directions (diagonals, longest reach).
  const Case cases[] = {{45, 0.15}, {-135, 0.20}, {0, 0.25}};
  for (const Case& c : cases) {
    hil::ClosedLoop& loop = freshLoop();
    const hil::JumpResult r = hil::runJumpTrial(loop, {c.deg * M_PI / 180, c.dist, 0.0});
    ASSERT_TRUE(r.accepted);
    ASSERT_TRUE(r.touched_down);
    // kp (q_ref - q) + kd (qd_ref - qd) + tau_ff at the tick's start and end
    // joint state: what the motor board executes, before its own clamp.
    for (int j = 0; j < kNumJoints; ++j)
      EXPECT_LE(r.peak_abs_tau_cmd[j], config::kRobot.limits.tau_max[j % kJointsPerLeg]) << c.deg << " joint " << j;
    EXPECT_LE(r.max_commanded_ratio, 1.0);
    // The torque the motors put out then stays inside the limit as well.
    EXPECT_LE(r.max_torque_ratio, 1.0);
  }
}
