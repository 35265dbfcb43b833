// The actuator model (hil/sim/actuator_model.hpp) against numbers worked
// out by hand from the Mini Cheetah constants: KT 0.05, R 0.173 ohm, 24 V,
// gear 6 / 6 / 9.33; motor 3 N m and firmware limit 17 / 17 / 26 N m on the
// public robot (4 N m and 24 / 24 / 26 in mini_cheetah_24nm, so the limits
// are read from the build's config where they differ).
#include <gtest/gtest.h>

#include <cmath>

#include "hil/sim/actuator_model.hpp"

using namespace omnileap;
using namespace omnileap::hil;

TEST(Actuator, ParamsFromConfig) {
  const auto& r = config::kRobot;
  const ActuatorParams knee = actuatorParamsForJoint(5);  // FL knee
  EXPECT_EQ(knee.gear_ratio, 9.33);
  EXPECT_EQ(knee.tau_max, r.limits.tau_max[config::kKnee]);
  EXPECT_EQ(actuatorParamsForJoint(9).gear_ratio, 6.0);  // RL abad
  EXPECT_EQ(actuatorParamsForJoint(10).tau_max, r.limits.tau_max[config::kHip]);  // RL hip
  EXPECT_EQ(knee.motor_kt, 0.05);
  EXPECT_EQ(knee.battery_voltage, 24.0);
}

TEST(Actuator, PdLaw) {
  JointCommand c;
  c.q_ref = 1.0;
  c.qd_ref = 2.0;
  c.kp = 10.0;
  c.kd = 0.5;
  c.tau_ff = -0.25;
  // 10 (1 - 0.4) + 0.5 (2 - 3) - 0.25 = 6 - 0.5 - 0.25
  EXPECT_DOUBLE_EQ(pdTorque(c, 0.4, 3.0), 5.25);
}

TEST(Actuator, TorqueSaturatesAtFirmwareLimit) {
  ActuatorParams hip = actuatorParamsForJoint(1), knee = actuatorParamsForJoint(2);
  const double motor_max = config::kRobot.actuator.motor_tau_max;
  // At rest the battery is no limit (V = i R = 4 N m / 0.075 * 0.173 = 9.2 V
  // at most): the joint gets the firmware limit or the motor's, the smaller.
  const double hip_limit = std::fmin(config::kRobot.limits.tau_max[config::kHip], 6.0 * motor_max);
  EXPECT_DOUBLE_EQ(motorOutputTorque(hip, 100.0, 0.0), hip_limit);
  EXPECT_DOUBLE_EQ(motorOutputTorque(hip, -100.0, 0.0), -hip_limit);
  EXPECT_DOUBLE_EQ(motorOutputTorque(knee, 40.0, 0.0), 26.0);  // 26 < 3 * 9.33
  EXPECT_NEAR(motorOutputTorque(knee, 10.0, 0.0), 10.0, 1e-12);
  // The motor's own limit (x 9.33) binds once the firmware clamp is raised.
  knee.tau_max = 100.0;
  EXPECT_NEAR(motorOutputTorque(knee, 60.0, 0.0), motor_max * 9.33, 1e-12);
  EXPECT_NEAR(motorOutputTorque(knee, -60.0, 0.0), -motor_max * 9.33, 1e-12);
  // Without the voltage model only the firmware clamp remains.
  knee.tau_max = 26.0;
  knee.voltage_limit = false;
  EXPECT_DOUBLE_EQ(motorOutputTorque(knee, 40.0, 50.0), 26.0);
}

TEST(Actuator, BackEmfLimitAtSpeedByHand) {
  const ActuatorParams knee = actuatorParamsForJoint(2);
  // Knee at 20 rad/s: back-EMF 2 * 0.05 * 9.33 * 20 = 18.66 V. Asking for
  // +26 N m needs i = 26 / 9.33 / 0.075 = 37.16 A, V = 6.43 + 18.66 > 24 V:
  // the voltage clamps at 24 V and the torque is 1.5 KT (24 - 18.66) / R.
  const double emf = 2 * 0.05 * 9.33 * 20.0;
  const double expected = 9.33 * 1.5 * 0.05 * (24.0 - emf) / 0.173;  // 21.60 N m
  EXPECT_NEAR(motorOutputTorque(knee, 26.0, 20.0), expected, 1e-9);
  EXPECT_NEAR(availableTorque(knee, +1.0, 20.0), expected, 1e-9);
  EXPECT_LT(expected, 26.0);
  // A small request at the same speed is within the voltage: delivered exactly.
  EXPECT_NEAR(motorOutputTorque(knee, 5.0, 20.0), 5.0, 1e-12);
  // Braking (torque against the motion) has the back-EMF on its side.
  EXPECT_NEAR(motorOutputTorque(knee, -26.0, 20.0), -26.0, 1e-12);
  // Faster still, the available torque keeps falling linearly with speed:
  // slope -9.33 * 1.5 KT * (2 KT 9.33) / R per rad/s.
  const double slope = 9.33 * 1.5 * 0.05 * (2 * 0.05 * 9.33) / 0.173;
  EXPECT_NEAR(availableTorque(knee, 1.0, 20.0) - availableTorque(knee, 1.0, 22.0), 2.0 * slope, 1e-9);
  // Hip (gear 6) at 30 rad/s: emf 18 V, 1.5 KT (24 - 18) / R * 6 = 15.61 N m,
  // below either config's hip limit.
  const ActuatorParams hip = actuatorParamsForJoint(1);
  EXPECT_NEAR(availableTorque(hip, -1.0, -30.0), 6 * 1.5 * 0.05 * 6.0 / 0.173, 1e-9);
}

TEST(Actuator, FrictionOpposesMotion) {
  const ActuatorParams a = actuatorParamsForJoint(4);
  EXPECT_EQ(jointFriction(a, 0.0), 0.0);
  EXPECT_LT(jointFriction(a, 0.05), 0.0);
  EXPECT_GT(jointFriction(a, -0.05), 0.0);
  // Well above the smoothing speed: damping 0.01 * qd plus the full 0.2 N m.
  EXPECT_NEAR(jointFriction(a, 10.0), -(0.01 * 10.0 + 0.2), 1e-9);
  EXPECT_NEAR(jointFriction(a, -10.0), 0.01 * 10.0 + 0.2, 1e-9);
  // Odd function.
  EXPECT_DOUBLE_EQ(jointFriction(a, 0.37), -jointFriction(a, -0.37));
}

TEST(Actuator, PassThroughPredicateMatchesTheMotorModel) {
  // motorPassesThrough is the simulator's shortcut test: it must say true
  // exactly when the motor model returns the request unchanged, over the
  // clamp, the voltage and the motor torque corners.
  for (int j = 0; j < 3; ++j) {
    for (bool vl : {true, false}) {
      ActuatorParams a = actuatorParamsForJoint(j);
      a.voltage_limit = vl;
      int passed = 0, total = 0;
      for (double qd = -45.0; qd <= 45.0; qd += 1.5) {
        for (double tau = -40.0; tau <= 40.0; tau += 0.25) {
          const bool p = motorPassesThrough(a, tau, qd);
          EXPECT_EQ(p, motorOutputTorque(a, tau, qd) == tau) << "joint " << j << " tau " << tau << " qd " << qd;
          passed += p;
          ++total;
        }
      }
      // Both outcomes occur (the grid spans the limits).
      EXPECT_GT(passed, 0);
      EXPECT_LT(passed, total);
    }
  }
}
