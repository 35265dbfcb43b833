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

#include "hil/closed_loop/draw_trial.hpp"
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

// The controller assumes 0.0202 m foot spheres; on point feet a rolling
// foot's leg odometry is off by 2 cm x the shank rate. The flight places
// the feet from accelerometer odometry (kJump.odometry_velocity_gain), so
// the landing point does not depend on the radius: with the leg odometry
// trusted (blend 0.2) these jumps landed 3-4 cm (20-25 %) short along the
// body's forward axis; now under 10 %.
TEST(LandingAccuracy, PointFeetLandWhereCommandedAlthoughTheControllerAssumesSpheres) {
  const Case cases[] = {{0, 0.15}, {90, 0.15}, {-135, 0.15}};
  for (const Case& c : cases) {
    hil::RobotDraw d = hil::nominalDraw(c.deg * M_PI / 180.0, c.dist);
    d.foot_radius = 0.0;
    hil::ClosedLoop loop(hil::plantSimConfig(d), hil::plantRobot(d));
    const hil::JumpResult r = hil::runDrawTrial(loop, d);
    ASSERT_TRUE(r.accepted);
    EXPECT_TRUE(r.success) << c.deg;
    EXPECT_LT(relativeError(r), 0.10) << c.deg << " deg";
  }
}

// Randomised plants with a tick of sensor and command latency: the joint
// rates jump at touchdown after the sample a command is limited on. These
// draws of `omnileap-sim --sweep 500 --randomize --seed 1` ask for 1.01,
// 1.05 and 1.07 x the limit with the 0.95 margin throughout; the 0.75
// impact margin (kJump.impact_torque_margin) keeps them within it.
TEST(LandingAccuracy, NoCommandedTorqueBeyondTheLimitOnRandomisedPlantsAtImpact) {
  for (uint64_t k : {4u, 11u, 16u}) {
    const hil::RobotDraw d = hil::drawRobot(1, k);
    hil::ClosedLoop loop(hil::plantSimConfig(d), hil::plantRobot(d));
    const hil::JumpResult r = hil::runDrawTrial(loop, d);
    ASSERT_TRUE(r.accepted);
    ASSERT_TRUE(r.touched_down) << "draw " << k;
    EXPECT_LE(r.max_commanded_ratio, 1.0) << "draw " << k;
  }
}
