// hil::tanhLanes (the joint friction's tanh, four at a time) against libm,
// and the simulator's lane actuators against the scalar friction law.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hil/sim/lane_tanh.hpp"
#include "hil/sim/robot_simulator.hpp"

using namespace omnileap;
using namespace omnileap::hil;

TEST(LaneTanh, MatchesLibmFromTinyToSaturated) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  for (int t = 0; t < 200000; ++t) {
    Eigen::Array<double, 4, 1> x;
    for (int l = 0; l < 4; ++l) x[l] = U(rng) * std::pow(10.0, 7.0 * std::fabs(U(rng)) - 5.0);  // 1e-5 .. 1e2
    const Eigen::Array<double, 4, 1> y = tanhLanes(x);
    for (int l = 0; l < 4; ++l) {
      const double ref = std::tanh(x[l]);
      worst = std::max(worst, std::fabs(y[l] - ref) / std::fabs(ref));
    }
  }
  EXPECT_LT(worst, 1e-15);
  // Exact cases: zero, tiny (tanh x = x), the odd symmetry, saturation.
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Array<double, 4, 1> a = tanhLanes(Eigen::Array<double, 4, 1>(0.0, 1e-300, -19.5, 40.0));
  EXPECT_EQ(a[0], 0.0);
  EXPECT_EQ(a[1], 1e-300);
  EXPECT_EQ(a[2], -1.0);
  EXPECT_EQ(a[3], 1.0);
  const Eigen::Array<double, 4, 1> b = tanhLanes(Eigen::Array<double, 4, 1>(0.3, -0.3, inf, -inf));
  EXPECT_EQ(b[0], -b[1]);
  EXPECT_EQ(b[2], 1.0);
  EXPECT_EQ(b[3], -1.0);
  EXPECT_TRUE(std::isnan(tanhLanes(Eigen::Array<double, 4, 1>::Constant(std::nan("")))[0]));
}

// The joint receives motor output + friction: appliedJointTorque() minus the
// sensed torque must be jointFriction(qd) of the state the step started
// from, for speeds from creeping to fast, both signs.
TEST(LaneTanh, SimulatorFrictionIsTheScalarFrictionLaw) {
  SimConfig cfg;
  cfg.contacts_enabled = false;
  RobotSimulator sim(cfg);
  dyn::RobotState s;
  s.position = Vec3(0, 0, 1);
  for (int j = 0; j < kNumJoints; ++j) {
    s.q[j] = config::kStandJoint[j % kJointsPerLeg];
    s.qd[j] = (j % 2 ? -1.0 : 1.0) * std::pow(10.0, -4.0 + 0.45 * j);  // 1e-4 .. 1e1 rad/s
  }
  sim.reset(s);
  ActuatorCommand cmd;  // motors off: the output is 0, so the friction is all
  sim.step(cmd, cfg.physics_dt);
  for (int j = 0; j < kNumJoints; ++j) {
    const double fr = jointFriction(actuatorParamsForJoint(j), s.qd[j]);
    const double got = sim.appliedJointTorque()[j] - sim.sensors().joints.tau[j];
    EXPECT_NEAR(got, fr, 1e-15 * (1.0 + std::fabs(fr))) << "joint " << j;
  }
}
