// The jump command -> take-off state mapping (ballistic arithmetic and Table
// I's box), the landing posture of the flight phase, and the bad-input guard.
#include <gtest/gtest.h>

#include <cmath>

#include "control/flight/flight_controller.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "control/safety/input_guard.hpp"
#include "control/takeoff/jump_command.hpp"

using namespace omnileap;

namespace {
const auto& T = config::kTakeoff;
bool insideBox(const jump::TakeoffTarget& t) {
  const double e = 1e-12;
  return std::abs(t.dp.x()) <= T.p_max.x + e && std::abs(t.dp.y()) <= T.p_max.y + e &&
         std::abs(t.v.x()) <= T.v_max.x + e && std::abs(t.v.y()) <= T.v_max.y + e && t.v.z() >= T.v_min.z &&
         t.v.z() <= T.v_max.z && t.a.z() >= T.a_min.z && t.a.z() <= T.a_max.z && t.dp.z() <= T.p_max.z + e &&
         t.dp.z() >= T.p_min.z - e;
}
SensorData standingSensors() {
  SensorData s;
  for (int leg = 0; leg < 4; ++leg)
    for (int j = 0; j < 3; ++j) s.joints.q[3 * leg + j] = config::kStandJoint[j];
  s.imu.accel = Vec3(0, 0, 9.81);
  return s;
}
}  // namespace

TEST(JumpCommand, BallisticDisplacementAddsUpToTheCommand) {
  // d = |dp_xy| + |v_xy| * (t_f + k_r) with t_f = 2 vz / g and k_r the
  // Raibert gain (the re-centring over feet placed k_r v ahead), along the
  // commanded direction.
  const double kr = config::kFlight.raibert_gain;
  for (double deg = -180; deg < 180; deg += 7.5) {
    const double th = deg * M_PI / 180;
    for (double d : {0.0, 0.05, 0.1, 0.15}) {
      const jump::TakeoffTarget t = jump::mapJumpCommand({th, d, 0.0});
      ASSERT_TRUE(t.valid);
      EXPECT_FALSE(t.clamped) << deg << " " << d;
      EXPECT_NEAR(t.flight_time, 2 * t.v.z() / config::kRobot.gravity, 1e-12);
      const double landed = t.dp.head<2>().norm() + t.v.head<2>().norm() * (t.flight_time + kr);
      EXPECT_NEAR(landed, d, 1e-12);
      EXPECT_NEAR(t.landing.x(), d * std::cos(th), 1e-12);
      EXPECT_NEAR(t.landing.y(), d * std::sin(th), 1e-12);
      // The Raibert shift stays under its cap, so the model holds.
      EXPECT_LE(kr * t.v.head<2>().norm(), config::kFlight.max_placement_shift);
      if (d > 0) {
        // Along the direction, not across it.
        EXPECT_NEAR(std::atan2(t.dp.y(), t.dp.x()), std::atan2(std::sin(th), std::cos(th)), 1e-9);
        EXPECT_NEAR(std::atan2(t.v.y(), t.v.x()), std::atan2(std::sin(th), std::cos(th)), 1e-9);
      }
      EXPECT_TRUE(insideBox(t));
    }
  }
}

TEST(JumpCommand, EightDirectionsAtFifteenCentimetresAreReachable) {
  // Sideways is the tightest: 0.10 m push + 0.16 m/s * (t_f + k_r) must reach 0.15 m.
  for (int k = 0; k < 8; ++k) {
    const double th = k * M_PI / 4;
    EXPECT_GE(jump::reachAlong(th, config::kJump.takeoff_vz), 0.15) << k;
  }
  const double tf = 2 * config::kJump.takeoff_vz / config::kRobot.gravity + config::kFlight.raibert_gain;
  EXPECT_NEAR(jump::reachAlong(M_PI / 2, config::kJump.takeoff_vz), 0.10 + 0.16 * tf, 1e-12);
  EXPECT_NEAR(jump::reachAlong(0, config::kJump.takeoff_vz), 0.15 + 0.30 * tf, 1e-12);
}

TEST(JumpCommand, TooFarIsClampedToTheReachAndFlagged) {
  const jump::TakeoffTarget t = jump::mapJumpCommand({0.3, 5.0, 0.0});
  ASSERT_TRUE(t.valid);
  EXPECT_TRUE(t.clamped);
  EXPECT_TRUE(insideBox(t));
  EXPECT_NEAR(t.dp.head<2>().norm() + t.v.head<2>().norm() * (t.flight_time + config::kFlight.raibert_gain), t.reach_m,
              1e-12);
  EXPECT_NEAR(t.landing.head<2>().norm(), t.reach_m, 1e-12);
  const jump::TakeoffTarget y = jump::mapJumpCommand({0.0, 0.1, 10.0});
  EXPECT_TRUE(y.clamped);
  EXPECT_NEAR(y.push_yaw + y.takeoff_yaw_rate * y.flight_time, y.max_yaw, 1e-12);
}

TEST(JumpCommand, YawSplitsBetweenPushAndFlight) {
  const jump::TakeoffTarget t = jump::mapJumpCommand({0.0, 0.1, 0.3});
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.push_yaw + t.takeoff_yaw_rate * t.flight_time, 0.3, 1e-12);
  EXPECT_LE(std::abs(t.push_yaw), config::kJump.max_push_yaw + 1e-12);
  EXPECT_LE(std::abs(t.takeoff_yaw_rate), config::kJump.max_takeoff_yaw_rate + 1e-12);
}

TEST(JumpCommand, BadCommandsAreInvalid) {
  EXPECT_FALSE(jump::mapJumpCommand({NAN, 0.1, 0}).valid);
  EXPECT_FALSE(jump::mapJumpCommand({0, INFINITY, 0}).valid);
  EXPECT_FALSE(jump::mapJumpCommand({0, -0.1, 0}).valid);
  EXPECT_FALSE(jump::mapJumpCommand({0, 0.1, NAN}).valid);
}

TEST(FlightPosture, FeetLandUnderTheHipsShiftedAlongTheVelocity) {
  const Vec3 v(0.2, -0.1, 0.0);
  const flight::LandingPosture lp = flight::landingPosture(v);
  ASSERT_TRUE(lp.reachable);
  const Vec3 shift = config::kFlight.raibert_gain * Vec3(v.x(), v.y(), 0);
  for (int leg = 0; leg < 4; ++leg) {
    const Vec3 foot = kin::footInBody(leg, lp.q.segment<3>(3 * leg));
    EXPECT_LT((foot - lp.foot_body[leg]).norm(), 1e-9);
    EXPECT_NEAR(foot.z(), -config::kFlight.landing_height, 1e-9);
    const kin::LegParams p = kin::legParams(leg);
    EXPECT_NEAR(foot.x() - p.abad_location.x(), shift.x(), 1e-9);
  }
  // The shift is capped.
  const flight::LandingPosture far = flight::landingPosture(Vec3(10, 0, 0));
  const Vec3 f0 = kin::footInBody(0, far.q.segment<3>(0));
  EXPECT_NEAR(f0.x() - kin::legParams(0).abad_location.x(), config::kFlight.max_placement_shift, 1e-9);
  ActuatorCommand cmd;
  flight::flightCommand(lp, cmd);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(cmd.joint[j].q_ref, lp.q[j]);
    EXPECT_EQ(cmd.joint[j].tau_ff, 0.0);
    EXPECT_GT(cmd.joint[j].kp, 0.0);
  }
}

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
