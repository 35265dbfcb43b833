// The bad-input guard: each bad input is named, the SAFE damping command
// and the output clamp.
#include <gtest/gtest.h>

#include <cmath>

#include "control/jump/input_guard.hpp"
#include "control/jump/jump_controller.hpp"

using namespace omnileap;

namespace {
SensorData standingSensors() {
  SensorData s;
  for (int leg = 0; leg < 4; ++leg)
    for (int j = 0; j < 3; ++j) s.joints.q[3 * leg + j] = config::kStandJoint[j];
  s.imu.accel = Vec3(0, 0, 9.81);
  return s;
}
}  // namespace

TEST(InputGuard, StandingSensorsAreFine) { EXPECT_EQ(jump::checkSensors(standingSensors()), jump::SafeReason::kNone); }

TEST(InputGuard, EachBadInputIsNamed) {
  SensorData s = standingSensors();
  s.joints.q[4] = NAN;
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kNonFiniteSensor);
  s = standingSensors();
  s.imu.accel.x() = INFINITY;
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kNonFiniteSensor);
  s = standingSensors();
  s.imu.orientation.coeffs() *= 2.0;
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kBadQuaternion);
  s = standingSensors();
  s.imu.gyro.z() = 100;
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kGyroOutOfRange);
  s = standingSensors();
  s.imu.accel.x() = 1e3;
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kAccelOutOfRange);
  s = standingSensors();
  s.joints.tau[5] = 1e3;
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kTorqueOutOfRange);
  s = standingSensors();
  s.joints.q[0] = config::kRobot.limits.q_max[0] + 1.0;
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kJointOutOfRange);
  s = standingSensors();
  s.joints.qd[2] = 10 * config::kRobot.limits.qd_max[2];
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kJointSpeedOutOfRange);
  s = standingSensors();
  s.imu.orientation = Quat(Eigen::AngleAxisd(1.2, Vec3::UnitX()));
  EXPECT_EQ(jump::checkSensors(s), jump::SafeReason::kTilt);
}

TEST(InputGuard, DampingCommandHasNoTorqueAndNoStiffness) {
  ActuatorCommand c;
  jump::dampingCommand(c);
  for (const auto& j : c.joint) {
    EXPECT_EQ(j.kp, 0.0);
    EXPECT_EQ(j.tau_ff, 0.0);
    EXPECT_EQ(j.kd, config::kJump.safe_kd);
  }
}

TEST(InputGuard, ClampKeepsTorquesInsideTheLimitsAndRejectsNaN) {
  ActuatorCommand c;
  for (int i = 0; i < 12; ++i) {
    c.joint[i].tau_ff = (i % 2 ? -1 : 1) * 1000.0;
    c.joint[i].kp = -5;
    c.joint[i].kd = 1e6;
  }
  ASSERT_TRUE(jump::clampCommand(c));
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(std::abs(c.joint[i].tau_ff), config::kRobot.limits.tau_max[i % 3]);
    EXPECT_EQ(c.joint[i].kp, config::kProtocol.kp_min);
    EXPECT_EQ(c.joint[i].kd, config::kProtocol.kd_max);
  }
  c.joint[7].qd_ref = NAN;
  EXPECT_FALSE(jump::clampCommand(c));
}

// The accelerometer beyond kImuLimits.max_accel is its saturation (a foot
// striking stiff ground): the controller goes SAFE only when it stays there
// for accel_over_samples consecutive samples; a shorter run, then a sample
// in range, starts the count again. The clipped samples are counted.
TEST(InputGuard, AccelerometerSaturationIsSafeOnlyWhenItPersists) {
  const int n = config::kImuLimits.accel_over_samples;
  ASSERT_GE(n, 2);
  jump::JumpController c;
  SensorData s = standingSensors();
  c.reset(s);
  ActuatorCommand out;
  auto tick = [&](double ax) {
    s.time += 0.001;
    s.imu.accel.x() = ax;
    c.tick(s, out);
    return c.status().phase;
  };
  const double over = 1.01 * config::kImuLimits.max_accel;
  for (int k = 0; k < n - 1; ++k) EXPECT_NE(tick(over), jump::Phase::kSafe) << k;
  EXPECT_NE(tick(0.0), jump::Phase::kSafe);
  for (int k = 0; k < n - 1; ++k) EXPECT_NE(tick(-over), jump::Phase::kSafe) << k;
  EXPECT_EQ(c.status().accel_clipped_samples, 2 * (n - 1));
  EXPECT_EQ(c.status().accel_over_max_run, n - 1);
  EXPECT_EQ(tick(-over), jump::Phase::kSafe);
  EXPECT_EQ(c.status().safe_reason, jump::SafeReason::kAccelOutOfRange);
  // Any other bad input in a clipped sample is still caught at once.
  c.reset(standingSensors());
  s = standingSensors();
  s.joints.qd[2] = 10 * config::kRobot.limits.qd_max[2];
  EXPECT_EQ(tick(over), jump::Phase::kSafe);
  EXPECT_EQ(c.status().safe_reason, jump::SafeReason::kJointSpeedOutOfRange);
}
