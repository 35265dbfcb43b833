// The model's mechanical end stops (SimConfig::joint_stops): a joint pressed
// into its stop settles where the stop's spring carries the torque; inside
// the range the stops change nothing (bit-identical runs); a damped robot
// that sinks onto its trunk rests with its knees at the 2.8 rad stop, where
// without the stops they fold past it.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/sim/robot_simulator.hpp"
#include "tests/unit/sim/standing_state.hpp"

using namespace omnileap;
using namespace omnileap::hil;
using omnileap::hil::testing::standingState;

namespace {

const config::JointLimits& kLim = config::kRobot.limits;
constexpr int kKnee = 2;  // FR knee

// The firmware's damped safe state: kp = 0, kd = safe_kd, no torque.
ActuatorCommand damped() {
  ActuatorCommand c;
  for (JointCommand& j : c.joint) j.kd = config::kJump.safe_kd;
  return c;
}

// Max over the knees of q after 2 s of the damped command from standing.
double kneeAfterDampedFall(bool stops, double* min_joint_margin) {
  SimConfig cfg;
  cfg.joint_stops = stops;
  RobotSimulator sim(cfg);
  sim.resetStanding();
  const ActuatorCommand d = damped();
  for (int i = 0; i < 2000; ++i) sim.step(d, 1e-3);
  EXPECT_FALSE(sim.diverged());
  double knee = -1e9, margin = 1e9;
  for (int j = 0; j < kNumJoints; ++j) {
    const int k = j % kJointsPerLeg;
    const double q = sim.truth().q[j];
    if (k == 2) knee = std::fmax(knee, q);
    margin = std::fmin(margin, std::fmin(q - kLim.q_min[k], kLim.q_max[k] - q));
  }
  if (min_joint_margin) *min_joint_margin = margin;
  return knee;
}

}  // namespace

// Free fall (no ground, no friction): the only torques on the knee are the
// motor's tau_ff and the stop's. At rest in the stop they cancel:
// q = q_max + tau / stiffness.
TEST(JointStops, AJointPressedIntoItsStopSettlesWhereTheSpringCarriesTheTorque) {
  SimConfig cfg;
  cfg.contacts_enabled = false;
  cfg.joint_friction = false;
  cfg.voltage_limit = false;
  RobotSimulator sim(cfg);
  dyn::RobotState s = standingState(1.0);
  s.q[kKnee] = 2.7;
  sim.reset(s);
  ActuatorCommand c;
  const double tau = 3.0;  // N m, folding the knee (+q) into its 2.8 rad stop
  c.joint[kKnee].tau_ff = tau;
  for (int i = 0; i < 1000; ++i) sim.step(c, 1e-3);
  EXPECT_NEAR(sim.truth().q[kKnee], kLim.q_max[kKnee % kJointsPerLeg] + tau / cfg.stop_stiffness, 1e-4);
  EXPECT_NEAR(sim.truth().qd[kKnee], 0.0, 1e-3);
  // The stop's torque is applied, not measured: the sensed torque stays the motor's.
  EXPECT_NEAR(sim.sensors().joints.tau[kKnee], tau, 1e-9);
  EXPECT_NEAR(sim.appliedJointTorque()[kKnee], 0.0, 1e-3);
}

TEST(JointStops, InsideTheRangeTheyChangeNothing) {
  SimConfig on, off;
  off.joint_stops = false;
  RobotSimulator a(on), b(off);
  a.resetStanding();
  b.resetStanding();
  ActuatorCommand c;
  for (int j = 0; j < kNumJoints; ++j) {
    c.joint[j].q_ref = config::kStandJoint[j % kJointsPerLeg];
    c.joint[j].kp = 80;
    c.joint[j].kd = 2;
  }
  for (int i = 0; i < 1000; ++i) {
    c.joint[1].q_ref = config::kStandJoint[1] + 0.2 * std::sin(i * 0.01);  // a hip that moves
    a.step(c, 1e-3);
    b.step(c, 1e-3);
  }
  EXPECT_EQ(a.truth().q, b.truth().q);
  EXPECT_EQ(a.truth().position, b.truth().position);
}

TEST(JointStops, ADampedRobotRestsOnItsKneeStops) {
  double margin = 0;
  const double with = kneeAfterDampedFall(true, &margin);
  // At the stop (within the start-up's 0.05 rad), every joint inside the range + 0.05.
  EXPECT_GT(with, kLim.q_max[2] - 0.05);
  EXPECT_LT(with, kLim.q_max[2] + 0.05);
  EXPECT_GT(margin, -0.05);
  // Without the stops the same fall folds a knee well past the real joint's range.
  const double without = kneeAfterDampedFall(false, nullptr);
  EXPECT_GT(without, kLim.q_max[2] + 0.1);
}
