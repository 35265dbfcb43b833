// The first state estimator against synthetic sensor data of a known motion:
// feet fixed on the ground, the body translating at a known velocity, joint
// angles from the leg IK (independent of the estimator's own code path, which
// uses forward kinematics and Jacobians).
#include <gtest/gtest.h>

#include <cmath>

#include "control/estimator/state_estimator.hpp"
#include "control/kinematics/leg_kinematics.hpp"

using namespace omnileap;

namespace {
// Sensors of a robot whose body is at p (world), level, feet at feet_world.
SensorData sensorsAt(const Vec3& p, const Vec3& v, const Vec3 feet_world[4], double t) {
  SensorData s;
  s.time = t;
  const double h = 1e-6;
  for (int leg = 0; leg < 4; ++leg) {
    Vec3 q, q2;
    EXPECT_EQ(kin::inverseKinematics(leg, feet_world[leg] - p, q), kin::IkStatus::kOk);
    EXPECT_EQ(kin::inverseKinematics(leg, feet_world[leg] - (p + v * h), q2), kin::IkStatus::kOk);
    s.joints.q.segment<3>(3 * leg) = q;
    s.joints.qd.segment<3>(3 * leg) = (q2 - q) / h;
  }
  s.imu.accel = Vec3(0, 0, config::kRobot.gravity);  // level, not accelerating
  return s;
}
void standingFeet(Vec3 feet[4]) {
  for (int leg = 0; leg < 4; ++leg) {
    Vec3 q(config::kStandJoint[0], config::kStandJoint[1], config::kStandJoint[2]);
    feet[leg] = kin::footInBody(leg, q);
    feet[leg].z() = 0.0;
  }
}
}  // namespace

TEST(StateEstimator, HeightFromLegKinematicsAtReset) {
  Vec3 feet[4];
  standingFeet(feet);
  const Vec3 p(0.0, 0.0, 0.2815);
  est::StateEstimator e(0.0);  // point feet: the synthetic feet are fixed points
  e.reset(sensorsAt(p, Vec3::Zero(), feet, 0.0));
  EXPECT_NEAR(e.state().p.z(), 0.2815, 1e-9);
  for (int leg = 0; leg < 4; ++leg) EXPECT_TRUE(e.state().contact[leg]);
}

TEST(StateEstimator, TracksAKnownTranslationOverFixedFeet) {
  Vec3 feet[4];
  standingFeet(feet);
  const Vec3 v(0.2, -0.1, 0.05);
  Vec3 p(0.0, 0.0, 0.26);
  est::StateEstimator e(0.0);  // point feet: the synthetic feet are fixed points
  e.reset(sensorsAt(p, v, feet, 0.0));
  const bool stance[4] = {true, true, true, true};
  for (int k = 1; k <= 300; ++k) {
    p += v * 0.001;
    e.update(sensorsAt(p, v, feet, k * 0.001), stance);
  }
  EXPECT_LT((e.state().v - v).norm(), 1e-4);
  EXPECT_LT((e.state().p - p).norm(), 1e-3);
}

TEST(StateEstimator, FlightIsBallisticFromTheImu) {
  Vec3 feet[4];
  standingFeet(feet);
  est::StateEstimator e(0.0);  // point feet: the synthetic feet are fixed points
  e.reset(sensorsAt(Vec3(0, 0, 0.28), Vec3::Zero(), feet, 0.0));
  const bool air[4] = {false, false, false, false};
  SensorData s = sensorsAt(Vec3(0, 0, 0.28), Vec3::Zero(), feet, 0.0);
  s.imu.accel.setZero();  // free fall: the accelerometer reads zero specific force
  s.joints.qd.setZero();
  for (int k = 1; k <= 100; ++k) {
    s.time = k * 0.001;
    e.update(s, air);
  }
  EXPECT_NEAR(e.state().v.z(), -config::kRobot.gravity * 0.1, 1e-9);
  EXPECT_NEAR(e.state().p.z(), 0.28 - 0.5 * config::kRobot.gravity * 0.01, 1e-9);
  for (int leg = 0; leg < 4; ++leg) EXPECT_FALSE(e.state().contact[leg]);
}

TEST(StateEstimator, ScheduledFootCountsOnlyAfterTouchdownForce) {
  Vec3 feet[4];
  standingFeet(feet);
  est::StateEstimator e(0.0);  // point feet: the synthetic feet are fixed points
  SensorData s = sensorsAt(Vec3(0, 0, 0.28), Vec3::Zero(), feet, 0.0);
  e.reset(s);
  const bool air[4] = {false, false, false, false};
  const bool stance[4] = {true, true, true, true};
  s.time = 0.001;
  e.update(s, air);
  s.time = 0.002;
  s.joints.tau.setZero();  // no load on the legs yet
  e.update(s, stance);
  for (int leg = 0; leg < 4; ++leg) EXPECT_FALSE(e.state().contact[leg]);
  // Load each leg with the torques of a 25 N vertical ground force: tau = -J^T f.
  for (int leg = 0; leg < 4; ++leg) {
    const Mat3 J = kin::footJacobian(leg, s.joints.q.segment<3>(3 * leg));
    s.joints.tau.segment<3>(3 * leg) = -J.transpose() * Vec3(0, 0, 25.0);
  }
  s.time = 0.003;
  e.update(s, stance);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_TRUE(e.state().contact[leg]);
    EXPECT_NEAR(e.state().foot_force_world[leg].z(), 25.0, 1e-9);
  }
}

// The velocity is the IMU prediction blended per tick towards the leg
// odometry: from rest, over a body moving at a constant v (accelerometer:
// no acceleration), v_k = v (1 - (1 - g)^k) exactly.
TEST(StateEstimator, VelocityGainIsTheLegOdometryBlendPerTick) {
  Vec3 feet[4];
  standingFeet(feet);
  const Vec3 v(0.3, -0.2, 0.1);
  const bool stance[4] = {true, true, true, true};
  for (double g : {0.0, 0.005, 0.2}) {
    Vec3 p(0.0, 0.0, 0.26);
    est::StateEstimator e(0.0);  // point feet: the synthetic feet are fixed points
    e.reset(sensorsAt(p, v, feet, 0.0));
    e.setVelocityGain(g);
    EXPECT_EQ(e.velocityGain(), g);
    const int n = 100;
    for (int k = 1; k <= n; ++k) {
      p += v * 0.001;
      e.update(sensorsAt(p, v, feet, k * 0.001), stance);
    }
    const Vec3 want = v * (1.0 - std::pow(1.0 - g, n));
    EXPECT_LT((e.state().v - want).norm(), 1e-5) << "gain " << g << ": " << e.state().v.transpose();
  }
}

TEST(StateEstimator, VelocityGainIsClampedAndIgnoresNonFinite) {
  est::StateEstimator e(0.0);
  EXPECT_EQ(e.velocityGain(), config::kEstimator.velocity_gain);
  e.setVelocityGain(2.0);
  EXPECT_EQ(e.velocityGain(), 1.0);
  e.setVelocityGain(-1.0);
  EXPECT_EQ(e.velocityGain(), 0.0);
  e.setVelocityGain(0.3);
  e.setVelocityGain(NAN);
  EXPECT_EQ(e.velocityGain(), 0.3);
}
