// The motor law evaluated at every physics step: the PD + feed-forward at a
// known error, the firmware clamp, the battery torque-speed limit, a
// non-finite command, and MuJoCo applying exactly that torque to the joint.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tools/omnileap-mujoco/motor_law.hpp"
#include "tools/omnileap-mujoco/mujoco_plant.hpp"

using namespace omnileap;
using namespace omnileap::mjtool;

namespace {

TEST(MotorLaw, TorqueAtAKnownError) {
  const hil::ActuatorParams a = hil::actuatorParamsForJoint(1);
  const omnileap_joint_command c{0.5, 1.0, 20.0, 0.5, 1.5};
  // 20 (0.5 - 0.4) + 0.5 (1.0 - 0.2) + 1.5 = 2 + 0.4 + 1.5 = 3.9 N m
  const MotorTorque t = motorLaw(c, 0.4, 0.2, a);
  EXPECT_NEAR(t.commanded, 3.9, 1e-12);
  EXPECT_NEAR(t.output, 3.9, 1e-12);
}

TEST(MotorLaw, FirmwareClampAndTorqueSpeedLimit) {
  hil::ActuatorParams a = hil::actuatorParamsForJoint(2);  // knee
  const omnileap_joint_command big{0.0, 0.0, 0.0, 0.0, 1e3};
  const MotorTorque t0 = motorLaw(big, 0.0, 0.0, a);
  EXPECT_DOUBLE_EQ(t0.commanded, 1e3);
  // At rest the motor torque limit or the firmware clamp binds, whichever is smaller.
  EXPECT_NEAR(t0.output, std::min(a.tau_max, a.gear_ratio * a.motor_tau_max), 1e-9);
  // Near the no-load speed V / (2 KT GR) the battery leaves almost nothing.
  const double qd_free = a.battery_voltage / (2.0 * a.motor_kt * a.gear_ratio);
  const MotorTorque t1 = motorLaw(big, 0.0, 0.99 * qd_free, a);
  EXPECT_GT(t1.output, 0.0);
  EXPECT_NEAR(t1.output, a.gear_ratio * 1.5 * a.motor_kt * (a.battery_voltage * 0.01) / a.resistance, 1e-9);
}

TEST(MotorLaw, NonFiniteCommandIsMotorOff) {
  const hil::ActuatorParams a = hil::actuatorParamsForJoint(0);
  omnileap_joint_command c{0.0, 0.0, 10.0, 1.0, std::numeric_limits<double>::quiet_NaN()};
  const MotorTorque t = motorLaw(c, 1.0, 1.0, a);
  EXPECT_EQ(t.commanded, 0.0);
  EXPECT_EQ(t.output, 0.0);
}

// One physics step of a robot floating in zero gravity with one joint
// commanded: MuJoCo's joint force is the motor law's torque, and the
// reported torque is that output.
TEST(MotorLaw, PlantAppliesTheLawAtEveryStep) {
  MjcfOptions o;
  MujocoPlant p;
  std::string err;
  ASSERT_TRUE(p.load(robotMjcf(o), o.mu, err)) << err;
  p.resetStanding(0.2);
  omnileap_command cmd{};
  for (int j = 0; j < kNumJoints; ++j) cmd.joint[j] = {config::kStandJoint[j % 3], 0.0, 30.0, 1.0, 0.0};
  cmd.joint[4].tau_ff = 2.0;
  const double q4 = p.q(4), qd4 = p.qd(4);
  p.step(cmd, p.model()->opt.timestep);  // exactly one physics step
  const MotorTorque expect = motorLaw(cmd.joint[4], q4, qd4, p.actuator(4));
  EXPECT_NEAR(p.lastTick().tau_out[4], expect.output, 1e-12);
  EXPECT_NEAR(p.data()->ctrl[4], expect.output, 1e-12);
  omnileap_sensors s;
  p.sensors(s);
  EXPECT_NEAR(s.tau[4], expect.output, 1e-12);
}

}  // namespace
