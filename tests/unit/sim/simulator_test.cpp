// The whole simulator (hil/sim/robot_simulator.hpp) on the real dynamics:
// statics of a standing robot, a drop, a limp fall, energy of free flight,
// the IMU on the simulated robot and bit-exact determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hil/sim/robot_simulator.hpp"
#include "tests/unit/sim/standing_state.hpp"

using namespace omnileap;
using namespace omnileap::hil;
using omnileap::hil::testing::standingState;

namespace {

const double kWeight = config::kSrb.mass * config::kRobot.gravity;  // 8.912 * 9.81

ActuatorCommand holdStand(double kp, double kd) {
  ActuatorCommand c;
  for (int j = 0; j < kNumJoints; ++j) {
    c.joint[j].q_ref = config::kStandJoint[j % kJointsPerLeg];
    c.joint[j].kp = kp;
    c.joint[j].kd = kd;
  }
  return c;
}

double standHeight() {
  double lowest = 0;
  const Vec12 q = standingState(0).q;
  for (int leg = 0; leg < kNumLegs; ++leg) lowest = std::fmin(lowest, kin::footInBody(leg, q.segment<3>(3 * leg)).z());
  return -lowest;
}

Vec3 totalFootForce(const ContactReport& r) {
  Vec3 f = Vec3::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) f += r.foot_force_world[leg];
  return f;
}

}  // namespace

void checkStanding(const SimConfig& cfg) {
  RobotSimulator sim(cfg);
  sim.resetStanding(0.3);
  const ActuatorCommand hold = holdStand(80, 2);
  const Vec3 p0 = sim.truth().position;
  for (int i = 0; i < 1000; ++i) sim.step(hold, 1e-3);
  const ContactReport& r = sim.contacts();
  const Vec3 f = totalFootForce(r);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(r.foot_in_contact[leg]) << leg;
  EXPECT_NEAR(f.z(), kWeight, 0.005 * kWeight);
  EXPECT_LT(f.head<2>().norm(), 1e-3 * kWeight);
  EXPECT_LT(sim.truth().v_body.norm(), 1e-4);
  EXPECT_LT(sim.truth().omega_body.norm(), 1e-4);
  EXPECT_LT(sim.truth().qd.norm(), 1e-3);
  EXPECT_LT((sim.truth().position - p0).norm(), 1e-4);  // 1 s more: no creep
  EXPECT_FALSE(r.body_contact_since_reset);
  EXPECT_GT(r.min_friction_margin, 0.0);
  // The body is where the kinematics says (depth of the foot springs < 1 mm).
  EXPECT_NEAR(sim.truth().position.z(), standHeight(), 0.03);
  // Yaw of the reset is kept: still 0.3 rad about z.
  const Vec3 x_axis = sim.truth().orientation * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), 0.3, 1e-3);
}

void checkDrop(const SimConfig& cfg) {
  RobotSimulator sim(cfg);
  sim.reset(standingState(standHeight() + 0.15));
  const ActuatorCommand hold = holdStand(80, 2);
  bool touched = false;
  for (int i = 0; i < 2000; ++i) {
    sim.step(hold, 1e-3);
    touched = touched || sim.contacts().foot_in_contact[0];
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(sim.truth().v_body.norm(), 1e-3);
  EXPECT_LT(sim.truth().omega_body.norm(), 1e-3);
  EXPECT_FALSE(sim.contacts().body_contact_since_reset);
  EXPECT_NEAR(totalFootForce(sim.contacts()).z(), kWeight, 0.01 * kWeight);
}

TEST(Simulator, StandingCarriesTheWeightAndStaysStill) { checkStanding(SimConfig{}); }
TEST(Simulator, DropFromFifteenCentimetresComesToRest) { checkDrop(SimConfig{}); }

// The fast setting of hil/sim/README.md: one 1 ms physics step per bus cycle.
SimConfig fastConfig() {
  SimConfig cfg;
  cfg.physics_dt = 1e-3;
  return cfg;
}
TEST(SimulatorFast, StandingCarriesTheWeightAndStaysStill) { checkStanding(fastConfig()); }
TEST(SimulatorFast, DropFromFifteenCentimetresComesToRest) { checkDrop(fastConfig()); }

TEST(Simulator, LimpRobotFallsOntoItsBody) {
  RobotSimulator sim;
  sim.reset(standingState(standHeight() + 0.05));
  const ActuatorCommand limp{};  // all gains and torques zero
  bool fell = false;
  double lowest_origin = 1.0;
  for (int i = 0; i < 2000; ++i) {
    sim.step(limp, 1e-3);
    fell = fell || sim.contacts().body_contact;
    lowest_origin = std::fmin(lowest_origin, sim.truth().position.z());
  }
  EXPECT_TRUE(fell);
  EXPECT_TRUE(sim.contacts().body_contact_since_reset);
  // The trunk rests on the ground instead of passing through it: its origin
  // stays above the ground (the box is 0.05 m below the origin).
  EXPECT_GT(lowest_origin, 0.0);
  EXPECT_GT(sim.contacts().body_force_world.z(), 0.0);
  EXPECT_FALSE(sim.diverged());
}

TEST(Simulator, KeepingTheBodyOffTheGroundIsNotAFall) {
  // Same limp drop with body forces ignored: detection still flags it.
  SimConfig cfg;
  cfg.body_contact_forces = false;
  RobotSimulator sim(cfg);
  sim.reset(standingState(standHeight() + 0.05));
  for (int i = 0; i < 1500; ++i) sim.step(ActuatorCommand{}, 1e-3);
  EXPECT_TRUE(sim.contacts().body_contact_since_reset);
}

// Free flight with gravity: no ground, no joint friction, no voltage
// model, zero torque. Semi-implicit Euler is symplectic: the energy error
// stays bounded and O(h) instead of growing; bound 1 % of the initial
// kinetic energy at h = 0.5 ms, and halving h must roughly halve it.
double energyDrift(double h) {
  SimConfig cfg;
  cfg.contacts_enabled = false;
  cfg.joint_friction = false;
  cfg.voltage_limit = false;
  cfg.physics_dt = h;
  RobotSimulator sim(cfg);
  dyn::RobotState s = standingState(10.0);
  s.omega_body = Vec3(1.0, -2.0, 0.5);
  s.v_body = Vec3(0.5, 0.2, 2.0);
  for (int j = 0; j < kNumJoints; ++j) s.qd[j] = 3.0 * std::sin(1.0 + j);
  sim.reset(s);
  const auto& m = sim.model();
  const double e0 = m.kineticEnergy(sim.truth()) + m.potentialEnergy(sim.truth());
  const double ke0 = m.kineticEnergy(sim.truth());
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    sim.step(ActuatorCommand{}, 1e-3);
    const double e = m.kineticEnergy(sim.truth()) + m.potentialEnergy(sim.truth());
    worst = std::fmax(worst, std::fabs(e - e0));
  }
  return worst / ke0;
}

TEST(Simulator, FreeFlightEnergyDriftIsBoundedAndFirstOrder) {
  const double d1 = energyDrift(0.5e-3);
  const double d2 = energyDrift(0.25e-3);
  EXPECT_LT(d1, 0.01) << "relative energy error at h = 0.5 ms";
  EXPECT_LT(d2, 0.7 * d1) << "halving h must shrink the error (first-order method)";
  EXPECT_GT(d1, 0.0);
}

// A hard PD push (torque and back-EMF limits active, knee ~25 rad/s): the
// jump's apex must not depend on the physics step, i.e. the default 0.5 ms
// and the fast 1 ms steps agree with a 0.25 ms reference within 1 cm.
double pushApex(double h) {
  SimConfig cfg;
  cfg.physics_dt = h;
  RobotSimulator sim(cfg);
  sim.resetStanding();
  double apex = 0, qd_max = 0;
  for (int i = 0; i < 1000; ++i) {
    ActuatorCommand c = holdStand(80, 2);
    if (i >= 200 && i < 330)
      for (int j = 0; j < kNumJoints; ++j) {
        const int k = j % kJointsPerLeg;
        c.joint[j].q_ref = k == 0 ? 0.0 : (k == 1 ? -0.3 : 0.6);
        c.joint[j].kp = 300;
        c.joint[j].kd = 3;
      }
    sim.step(c, 1e-3);
    apex = std::fmax(apex, sim.truth().position.z());
    qd_max = std::fmax(qd_max, sim.truth().qd.cwiseAbs().maxCoeff());
  }
  EXPECT_FALSE(sim.diverged());
  EXPECT_GT(qd_max, 15.0);  // fast enough for the back-EMF limit to matter
  return apex;
}

TEST(Simulator, JumpApexConvergesWithThePhysicsStep) {
  const double ref = pushApex(0.25e-3);
  EXPECT_GT(ref, standHeight() + 0.2);  // it did jump
  EXPECT_NEAR(pushApex(0.5e-3), ref, 0.01);
  EXPECT_NEAR(pushApex(1e-3), ref, 0.01);
}

TEST(Simulator, ImuAtRestAndFreeFall) {
  RobotSimulator sim;
  sim.resetStanding();
  const ActuatorCommand hold = holdStand(80, 2);
  for (int i = 0; i < 200; ++i) sim.step(hold, 1e-3);
  const SensorData d = sim.sensors();
  EXPECT_NEAR((d.imu.accel - Vec3(0, 0, 9.81)).norm(), 0.0, 5e-3);
  EXPECT_LT(d.imu.gyro.norm(), 1e-4);
  EXPECT_NEAR(d.time, 0.2, 1e-12);
  // Joint sensors: the standing PD's measured torque balances the load
  // (knees push, so nonzero), and q is the truth.
  EXPECT_TRUE(d.joints.q == sim.truth().q);
  EXPECT_GT(std::fabs(d.joints.tau[2]), 0.5);

  // A robot placed at a known attitude, in free fall (no ground), at rest:
  // the IMU reports that quaternion and zero specific force.
  SimConfig cfg;
  cfg.contacts_enabled = false;
  RobotSimulator fall(cfg);
  dyn::RobotState s = standingState(5.0);
  const Quat q = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  s.orientation = q;
  fall.reset(s);
  EXPECT_NEAR((fall.sensors().imu.orientation.coeffs() - q.coeffs()).norm(), 0.0, 1e-15);
  fall.step(ActuatorCommand{}, 1e-3);
  const ImuSample imu = fall.sensors().imu;
  EXPECT_NEAR(std::fabs(imu.orientation.dot(q)), 1.0, 1e-12);  // no rotation started
  EXPECT_LT(imu.accel.norm(), 1e-9);
  EXPECT_NEAR(fall.truth().v_body.norm(), 9.81e-3, 1e-9);  // fell at g for 1 ms
}

TEST(Simulator, SameInputsGiveBitIdenticalStates) {
  SimConfig cfg;
  cfg.imu.gyro_noise_std = 0.01;
  cfg.imu.accel_noise_std = 0.1;
  RobotSimulator a(cfg), b(cfg);
  a.resetStanding();
  b.resetStanding();
  for (int i = 0; i < 800; ++i) {
    ActuatorCommand c = holdStand(60, 1.5);
    for (int j = 0; j < kNumJoints; ++j) c.joint[j].q_ref += 0.3 * std::sin(0.02 * i + j);
    c.joint[2].tau_ff = (i > 300 && i < 400) ? 20.0 : 0.0;
    a.step(c, 1e-3);
    b.step(c, 1e-3);
  }
  const dyn::RobotState &sa = a.truth(), &sb = b.truth();
  EXPECT_TRUE(sa.q == sb.q && sa.qd == sb.qd && sa.position == sb.position && sa.v_body == sb.v_body &&
              sa.omega_body == sb.omega_body && sa.orientation.coeffs() == sb.orientation.coeffs());
  const SensorData da = a.sensors(), db = b.sensors();
  EXPECT_TRUE(da.imu.accel == db.imu.accel && da.imu.gyro == db.imu.gyro && da.joints.tau == db.joints.tau);
  // And the run did something: the legs moved.
  EXPECT_GT(sa.qd.norm(), 0.01);
}

TEST(Simulator, BadInputIsHandled) {
  RobotSimulator sim;
  sim.resetStanding();
  ActuatorCommand c = holdStand(80, 2);
  c.joint[4].kp = std::nan("");
  const double t0 = sim.time();
  sim.step(c, 1e-3);
  EXPECT_TRUE(sim.truth().q.allFinite());
  EXPECT_EQ(sim.sensors().joints.tau[4], 0.0);  // that motor is off
  sim.step(c, -1.0);                            // ignored
  sim.step(c, std::nan(""));
  EXPECT_EQ(sim.time(), t0 + 1e-3);
}

#ifdef EIGEN_RUNTIME_NO_MALLOC
TEST(Simulator, StepNeverAllocates) {
  // Eigen asserts (aborts) on any heap allocation while this is off: covers
  // the foot path, the fallen (CRBA + Cholesky) path and the IMU noise.
  SimConfig cfg;
  cfg.imu.gyro_noise_std = 0.01;
  RobotSimulator sim(cfg);
  sim.reset(standingState(standHeight() + 0.05));
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 1500; ++i) sim.step(ActuatorCommand{}, 1e-3);
  const SensorData d = sim.sensors();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(sim.contacts().body_contact_since_reset);
  EXPECT_TRUE(d.joints.q.allFinite());
}
#endif

TEST(Simulator, SensedTorqueIsTheMeanOverTheActuatorSubsteps) {
  // One physics step from a known state: the motor output the sensors
  // report must be the mean over actuator_substeps PD evaluations along
  // q + qd t, each through the motor model, worked out here sub-step by
  // sub-step. Gains and speeds span unsaturated joints, joints that
  // saturate at some sub-steps only, and joints saturated throughout.
  SimConfig cfg;
  cfg.contacts_enabled = false;
  RobotSimulator sim(cfg);
  dyn::RobotState s = standingState(1.0);
  ActuatorCommand cmd;
  for (int j = 0; j < kNumJoints; ++j) {
    s.qd[j] = -30.0 + 5.0 * j;
    cmd.joint[j].q_ref = s.q[j] + 0.02 * (j % 5) - 0.04;
    cmd.joint[j].qd_ref = 0.5 * (j % 3);
    cmd.joint[j].kp = j == 6 ? 0.0 : 20.0 + 600.0 * (j % 4);
    cmd.joint[j].kd = 0.5 + 0.1 * j;
    cmd.joint[j].tau_ff = j % 2 ? 3.0 : -2.0;
  }
  // Joint 0 (abad, 17 N m) by hand: PD 1000 (0.02 - 20 t) = 20, 17.5, 15,
  // 12.5 N m at the four sub-steps of 0.125 ms: the first two clamp.
  s.qd[0] = 20.0;
  cmd.joint[0] = JointCommand{};
  cmd.joint[0].q_ref = s.q[0] + 0.02;
  cmd.joint[0].kp = 1000.0;
  sim.reset(s);
  const double h = cfg.physics_dt;
  sim.step(cmd, h);
  const int ns = cfg.actuator_substeps;
  ASSERT_GT(ns, 1);
  int partly_saturated = 0, never_saturated = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const ActuatorParams a = actuatorParamsForJoint(j);
    double sum = 0.0;
    int sat = 0;
    for (int k = 0; k < ns; ++k) {
      const double q = s.q[j] + s.qd[j] * (k * h / ns);
      const double want = pdTorque(cmd.joint[j], q, s.qd[j]);
      const double got = motorOutputTorque(a, want, s.qd[j]);
      sat += got != want;
      sum += got;
    }
    partly_saturated += sat > 0 && sat < ns;
    never_saturated += sat == 0 && cmd.joint[j].kp != 0.0 && s.qd[j] != 0.0;
    EXPECT_NEAR(sim.sensors().joints.tau[j], sum / ns, 1e-12 * (1.0 + std::abs(sum))) << "joint " << j;
  }
  // Both cases of the simulator's shortcut occur: all sub-steps inside the
  // motor's pass-through interval, and some outside.
  EXPECT_GT(partly_saturated, 0);
  EXPECT_GT(never_saturated, 0);
}

// footPositionsWorld (closed-form legs on the simulator's cached joint
// cos/sin) against the tree kinematics of the model, on states reached by
// stepping (so the cache has been refreshed by physics steps) and after a
// reset to an arbitrary pose.
TEST(Simulator, FootPositionsEqualTheTreeKinematics) {
  RobotSimulator sim;
  auto check = [&](const char* what) {
    Vec3 fast[kNumLegs], tree[kNumLegs];
    sim.footPositionsWorld(fast);
    sim.model().footPositionsWorld(sim.truth(), tree);
    for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_LT((fast[leg] - tree[leg]).norm(), 1e-12) << what << " leg " << leg;
  };
  sim.resetStanding();
  check("standing");
  ActuatorCommand c;
  for (int j = 0; j < kNumJoints; ++j) {
    c.joint[j].q_ref = config::kStandJoint[j % kJointsPerLeg] + 0.3 * ((j % 5) - 2);
    c.joint[j].kp = 60.0;
    c.joint[j].kd = 1.0;
  }
  for (int i = 0; i < 50; ++i) sim.step(c, 1e-3);
  check("moving");
  dyn::RobotState s;
  s.orientation = Quat(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  s.position = Vec3(0.4, -1.2, 0.9);
  for (int j = 0; j < kNumJoints; ++j) s.q[j] = 0.37 * j - 2.0;
  sim.reset(s);
  check("reset");
}
