// The plant's I/O imperfections of hil/sim: whole-tick sensor and command
// latency (delay_line.hpp), the joints' CAN-reply quantisation
// (joint_reply_quantizer.hpp), and the per-joint torque-constant and
// friction factors of SimConfig.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "drivers/actuator/actuator_protocol.hpp"
#include "hil/sim/robot_simulator.hpp"

using namespace omnileap;
using namespace omnileap::hil;

namespace {

dyn::RobotState airborne() {
  dyn::RobotState s;
  for (int j = 0; j < kNumJoints; ++j) s.q[j] = config::kStandJoint[j % kJointsPerLeg];
  s.position = Vec3(0, 0, 1.0);
  return s;
}

bool sameBits(const Vec12& a, const Vec12& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 12) == 0; }

}  // namespace

TEST(DelayLine, OutputIsTheValuePushedDelayTicksAgo) {
  for (int k = 0; k <= kMaxDelayTicks; ++k) {
    DelayLine<int> line(k);
    for (int i = 0; i < 20; ++i) {
      const int out = line.push(100 + i);
      // Before k values are in, the first value stands in for the history.
      EXPECT_EQ(out, i >= k ? 100 + i - k : 100) << "k " << k << " tick " << i;
    }
    line.restart();
    EXPECT_EQ(line.push(7), 7);  // a restart forgets the history
  }
  EXPECT_EQ(DelayLine<int>(-3).delay(), 0);
  EXPECT_EQ(DelayLine<int>(99).delay(), kMaxDelayTicks);
}

TEST(PlantLatency, AStepCommandActsExactlyKTicksLater) {
  // Motors off for 5 ticks, then 1 N m feed-forward on every joint: the
  // measured torque (motor output during the last step) turns 1 at tick
  // 5 + k, never earlier or later.
  for (int k = 0; k <= 2; ++k) {
    SimConfig cfg;
    cfg.contacts_enabled = false;
    cfg.command_delay_ticks = k;
    RobotSimulator sim(cfg);
    sim.reset(airborne());
    ActuatorCommand off, on;
    for (auto& j : on.joint) j.tau_ff = 1.0;
    for (int i = 0; i < 12; ++i) {
      sim.step(i < 5 ? off : on, 1e-3);
      const double want = i >= 5 + k ? 1.0 : 0.0;
      for (int j = 0; j < kNumJoints; ++j) ASSERT_EQ(sim.sensors().joints.tau[j], want) << "k " << k << " tick " << i;
      EXPECT_EQ(sim.appliedCommand().joint[0].tau_ff, want);
    }
  }
}

TEST(PlantLatency, SensorsAreTheSampleOfKTicksAgoBitForBit) {
  SimConfig now_cfg;
  now_cfg.contacts_enabled = false;
  for (int k = 1; k <= 2; ++k) {
    SimConfig late_cfg = now_cfg;
    late_cfg.sensor_delay_ticks = k;
    RobotSimulator now(now_cfg), late(late_cfg);
    now.reset(airborne());
    late.reset(airborne());
    SensorData history[40];
    history[0] = now.sensors();
    ActuatorCommand cmd;
    for (int i = 1; i < 40; ++i) {
      for (int j = 0; j < kNumJoints; ++j) cmd.joint[j].tau_ff = std::sin(0.3 * i + j);
      now.step(cmd, 1e-3);
      late.step(cmd, 1e-3);
      history[i] = now.sensors();
      const SensorData& want = history[i >= k ? i - k : 0];
      const SensorData got = late.sensors();
      ASSERT_EQ(got.time, want.time) << "k " << k << " tick " << i;
      EXPECT_TRUE(sameBits(got.joints.q, want.joints.q));
      EXPECT_TRUE(sameBits(got.joints.tau, want.joints.tau));
      EXPECT_EQ(got.imu.sequence, want.imu.sequence);
      // The plant itself is not delayed: the truth is the same.
      EXPECT_TRUE(sameBits(late.truth().qd, now.truth().qd));
    }
  }
}

TEST(JointQuantisation, DecodedValueIsTheLowerEndOfItsStepWithinHalfAStepOfTheMidpoint) {
  const JointReplyQuantizer qz;
  const auto& pr = config::kProtocol;
  // Steps of the protocol: 16-bit position over +-12.5 rad, 12-bit velocity
  // over +-65 rad/s, 12-bit torque over +-18 N m (Mini Cheetah config, no
  // extra ratio).
  EXPECT_DOUBLE_EQ(qz.positionStep(0), (pr.p_max - pr.p_min) / 65535.0);
  EXPECT_DOUBLE_EQ(qz.velocityStep(0), (pr.v_max - pr.v_min) / 4095.0);
  EXPECT_DOUBLE_EQ(qz.torqueStep(0), (pr.t_max - pr.t_min) / 4095.0);
  GaussianRng g(11);
  double worst_p = 0, worst_v = 0, worst_t = 0;
  for (int n = 0; n < 2000; ++n) {
    JointSensors in;
    for (int j = 0; j < kNumJoints; ++j) {
      in.q[j] = -3.0 + 6.0 * g.uniform();
      in.qd[j] = -40.0 + 80.0 * g.uniform();
      in.tau[j] = -17.0 + 34.0 * g.uniform();
    }
    JointSensors out = in;
    qz.apply(out);
    for (int j = 0; j < kNumJoints; ++j) {
      const double sp = qz.positionStep(j), sv = qz.velocityStep(j), st = qz.torqueStep(j);
      // |x - (decoded + step / 2)| <= step / 2 (+ the encoder's 1e-6-code nudge).
      const double ep = std::abs(in.q[j] - (out.q[j] + 0.5 * sp)) / (0.5 * sp);
      const double ev = std::abs(in.qd[j] - (out.qd[j] + 0.5 * sv)) / (0.5 * sv);
      const double et = std::abs(in.tau[j] - (out.tau[j] + 0.5 * st)) / (0.5 * st);
      ASSERT_LE(ep, 1.0 + 1e-5) << in.q[j];
      ASSERT_LE(ev, 1.0 + 1e-5) << in.qd[j];
      ASSERT_LE(et, 1.0 + 1e-5) << in.tau[j];
      worst_p = std::fmax(worst_p, ep), worst_v = std::fmax(worst_v, ev), worst_t = std::fmax(worst_t, et);
      // On the grid: an exact code.
      const double code = (out.q[j] - pr.p_min) / sp;
      EXPECT_NEAR(code, std::round(code), 1e-6);
    }
  }
  // The bound is reached (values cover whole steps), so it is the tight one.
  EXPECT_GT(worst_p, 0.99);
  EXPECT_GT(worst_v, 0.99);
  EXPECT_GT(worst_t, 0.99);
  // Beyond the torque field's range the reply carries the range end, as on
  // the robot (with the Mini Cheetah protocol a 26 N m knee reads 18 N m).
  JointSensors big;
  big.tau[2] = pr.t_max + 8.0;
  big.tau[5] = pr.t_min - 8.0;
  qz.apply(big);
  EXPECT_DOUBLE_EQ(big.tau[2], pr.t_max);
  EXPECT_DOUBLE_EQ(big.tau[5], pr.t_min);
}

TEST(JointQuantisation, SimulatorSensorsAreQuantisedAndTheTruthIsNot) {
  SimConfig cfg;
  cfg.quantize_joint_sensors = true;
  RobotSimulator q_sim(cfg), exact(SimConfig{});
  q_sim.resetStanding();
  exact.resetStanding();
  // Quantising the readings does not touch the plant.
  EXPECT_TRUE(sameBits(q_sim.truth().q, exact.truth().q));
  const JointReplyQuantizer qz;
  JointSensors want = exact.sensors().joints;
  qz.apply(want);
  const JointSensors got = q_sim.sensors().joints;
  EXPECT_TRUE(sameBits(got.q, want.q));
  EXPECT_TRUE(sameBits(got.qd, want.qd));
  EXPECT_TRUE(sameBits(got.tau, want.tau));
  EXPECT_FALSE(sameBits(got.q, exact.sensors().joints.q));
}

TEST(PlantActuators, TorqueConstantScalesWhatTheJointGetsNotWhatTheMotorReports) {
  // Motor board asks for tau with its nominal KT: the joint gets kt_scale *
  // tau, the reply (current x nominal KT) still says tau. Friction off, no
  // saturation.
  SimConfig nominal, scaled;
  nominal.contacts_enabled = scaled.contacts_enabled = false;
  nominal.joint_friction = scaled.joint_friction = false;
  for (int j = 0; j < kNumJoints; ++j) scaled.kt_scale[j] = 0.9 + 0.02 * j;
  RobotSimulator a(nominal), b(scaled);
  a.reset(airborne());
  b.reset(airborne());
  ActuatorCommand cmd;
  for (int j = 0; j < kNumJoints; ++j) cmd.joint[j].tau_ff = 2.0 - 0.3 * j;
  a.step(cmd, 0.5e-3);  // one physics step from rest
  b.step(cmd, 0.5e-3);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(b.sensors().joints.tau[j], a.sensors().joints.tau[j]);
    EXPECT_EQ(b.sensors().joints.tau[j], cmd.joint[j].tau_ff);
    EXPECT_NEAR(b.appliedJointTorque()[j], scaled.kt_scale[j] * cmd.joint[j].tau_ff, 1e-15);
  }
}

TEST(PlantActuators, FrictionFactorScalesDampingAndDryFriction) {
  SimConfig cfg;
  cfg.contacts_enabled = false;
  for (int j = 0; j < kNumJoints; ++j) cfg.joint_friction_scale[j] = 0.5 + 0.125 * j;
  RobotSimulator sim(cfg);
  dyn::RobotState s = airborne();
  for (int j = 0; j < kNumJoints; ++j) s.qd[j] = -3.0 + 0.5 * j;
  sim.reset(s);
  sim.step(ActuatorCommand{}, 0.5e-3);  // motors off: the joint gets friction only
  for (int j = 0; j < kNumJoints; ++j) {
    const double fr = jointFriction(actuatorParamsForJoint(j), s.qd[j]);
    EXPECT_NEAR(sim.appliedJointTorque()[j], cfg.joint_friction_scale[j] * fr, 1e-12) << j;
  }
}
