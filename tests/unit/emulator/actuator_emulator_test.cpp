// The built-in model on CAN (hil/emulator/actuator_emulator.hpp), driven
// with raw frames: one reply per frame carrying the model's state, the
// REST / motor-mode behaviour of the Ben Katz board, set-zero, the CAN
// timeout, the IMU frames, and a stand held through CAN.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "drivers/imu/imu_frames.hpp"
#include "tests/unit/firmware_io/fw_rig.hpp"

using namespace omnileap;
using actuator::SpecialCommand;

namespace {

const config::ActuatorProtocol& P = config::kProtocol;
const double kPosStep = actuator::quantStep(P.p_min, P.p_max, actuator::kPosBits);
const double kVelStep = actuator::quantStep(P.v_min, P.v_max, actuator::kVelBits);

// Frames the model sent on `bus` during tick `tick`.
std::vector<can::CanFrame> sentBy(const rig::Rig& r, int64_t tick, int bus) {
  std::vector<can::CanFrame> out;
  for (const rig::Tapped& t : r.toFirmware())
    if (t.tick == tick && t.bus == bus) out.push_back(t.frame);
  return out;
}

can::CanFrame commandFrame(int joint, const JointCommand& c) {
  can::CanFrame f;
  actuator::encodeCommand(c, P, uint8_t(config::kCanMap.joint[joint].motor_id), f);
  return f;
}

can::CanFrame specialFrame(int joint, SpecialCommand c) {
  can::CanFrame f;
  actuator::encodeSpecial(c, uint8_t(config::kCanMap.joint[joint].motor_id), f);
  return f;
}

TEST(ActuatorEmulator, OneCommandFrameGetsExactlyOneReplyWithTheModelsState) {
  rig::Rig r;
  const int j = 4;  // FL_hip: bus 1, motor 2
  const int bus = config::kCanMap.joint[j].bus;
  ASSERT_EQ(bus, 1);
  r.injectToModel(bus, commandFrame(j, JointCommand{}));
  r.finish();
  const SensorData s = r.sim().sensors();  // the state at the end of the step, which the reply carries
  for (int b = 0; b < config::kNumCanBuses; ++b) {
    const auto frames = sentBy(r, 0, b);
    if (b != bus) {
      EXPECT_TRUE(frames.empty()) << "bus " << b;
      continue;
    }
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].id, P.master_id);
    EXPECT_EQ(frames[0].dlc, 6);
    actuator::MotorReply rep;
    ASSERT_EQ(actuator::decodeReply(frames[0], P, rep), actuator::DecodeStatus::kOk);
    EXPECT_EQ(rep.motor_id, 2);
    // The encoder truncates: decoded within one step at or below the model's value.
    EXPECT_LE(rep.position, s.joints.q[j] + 1e-9);
    EXPECT_GT(rep.position, s.joints.q[j] - kPosStep);
    EXPECT_LE(std::fabs(rep.velocity - s.joints.qd[j]), kVelStep);
  }
  // Two frames to one motor in one tick: two replies; a frame to ID 7 (no motor): none.
  r.injectToModel(bus, commandFrame(j, JointCommand{}));
  r.injectToModel(bus, specialFrame(j, SpecialCommand::kExitMotorMode));
  can::CanFrame stray = commandFrame(j, JointCommand{});
  stray.id = 7;
  r.injectToModel(bus, stray);
  r.finish();
  EXPECT_EQ(sentBy(r, 1, bus).size(), 2u);
  EXPECT_EQ(r.emu().unknownFrames(), 1u);
  EXPECT_EQ(r.emu().counters(j).replies, 3u);
}

TEST(ActuatorEmulator, RestModeAppliesNoTorqueUntilEnterAndAfterExit) {
  rig::Rig r;
  const int j = 2;  // FR_knee
  JointCommand c;
  c.q_ref = 1.0;
  c.kp = 40.0;
  c.kd = 1.0;
  c.tau_ff = 2.0;
  r.injectToModel(0, commandFrame(j, c));
  r.finish();
  EXPECT_FALSE(r.emu().motorMode(j));
  EXPECT_EQ(r.emu().appliedCommand().joint[j].kp, 0.0);
  EXPECT_EQ(r.emu().appliedCommand().joint[j].tau_ff, 0.0);
  EXPECT_EQ(r.emu().counters(j).replies, 1u);  // it answered all the same

  r.injectToModel(0, specialFrame(j, SpecialCommand::kEnterMotorMode));
  r.finish();
  EXPECT_TRUE(r.emu().motorMode(j));
  EXPECT_EQ(r.emu().appliedCommand().joint[j].kp, 0.0);  // enters with a zero command

  r.injectToModel(0, commandFrame(j, c));
  r.finish();
  JointCommand wire;
  ASSERT_TRUE(actuator::decodeCommand(commandFrame(j, c), P, wire));
  const JointCommand& a = r.emu().appliedCommand().joint[j];
  EXPECT_EQ(a.q_ref, wire.q_ref);
  EXPECT_EQ(a.kp, wire.kp);
  EXPECT_EQ(a.kd, wire.kd);
  EXPECT_EQ(a.tau_ff, wire.tau_ff);
  EXPECT_NEAR(a.kp, 40.0, actuator::quantStep(P.kp_min, P.kp_max, actuator::kGainBits));

  r.injectToModel(0, specialFrame(j, SpecialCommand::kExitMotorMode));
  r.finish();
  EXPECT_FALSE(r.emu().motorMode(j));
  EXPECT_EQ(r.emu().appliedCommand().joint[j].kp, 0.0);
  EXPECT_EQ(r.emu().counters(j).enters, 1u);
  EXPECT_EQ(r.emu().counters(j).specials, 2u);
  EXPECT_EQ(r.emu().counters(j).commands, 2u);
}

TEST(ActuatorEmulator, SetZeroMakesThePresentPositionZero) {
  rig::Rig r;
  const int j = 1;  // FR_hip, standing at -0.8 rad
  r.injectToModel(0, specialFrame(j, SpecialCommand::kSetZero));
  r.finish();
  r.injectToModel(0, commandFrame(j, JointCommand{}));
  r.finish();
  const auto frames = sentBy(r, 1, 0);
  ASSERT_EQ(frames.size(), 1u);
  actuator::MotorReply rep;
  ASSERT_EQ(actuator::decodeReply(frames[0], P, rep), actuator::DecodeStatus::kOk);
  // The model barely moved in 1 ms with no torque: within 0.01 rad of the new zero,
  // and the hip no longer reads -0.8.
  EXPECT_NEAR(rep.position, 0.0, 0.01);
  EXPECT_NEAR(r.sim().sensors().joints.q[j], -0.8, 0.05);
}

TEST(ActuatorEmulator, CanTimeoutZeroesTheCommandAfter25SilentTicks) {
  rig::Rig r;
  const int j = 0;
  r.injectToModel(0, specialFrame(j, SpecialCommand::kEnterMotorMode));
  r.finish();
  JointCommand c;
  c.kp = 20.0;
  c.kd = 0.5;
  r.injectToModel(0, commandFrame(j, c));
  r.finish();  // the tick that received the command: idle count 0
  for (int k = 1; k < 25; ++k) {
    r.finish();
    ASSERT_GT(r.emu().appliedCommand().joint[j].kp, 0.0) << "silent tick " << k;
  }
  r.finish();  // the 25th silent tick
  EXPECT_EQ(r.emu().appliedCommand().joint[j].kp, 0.0);
  EXPECT_EQ(r.emu().appliedCommand().joint[j].kd, 0.0);
  EXPECT_EQ(r.emu().counters(j).timeouts, 1u);
  EXPECT_TRUE(r.emu().motorMode(j));  // still in motor mode; the next command applies again
  r.injectToModel(0, commandFrame(j, c));
  r.finish();
  EXPECT_GT(r.emu().appliedCommand().joint[j].kp, 0.0);
}

TEST(ActuatorEmulator, ReplyStreamStaysFiniteAndInRangeUnderWildCommands) {
  rig::Rig r;
  for (int j = 0; j < kNumJoints; ++j)
    r.injectToModel(config::kCanMap.joint[j].bus, specialFrame(j, SpecialCommand::kEnterMotorMode));
  r.finish();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    for (int j = 0; j < kNumJoints; ++j) {
      JointCommand c;
      c.q_ref = 3.0 * u(rng);
      c.qd_ref = 10.0 * u(rng);
      c.kp = 60.0 * (1.0 + u(rng));
      c.kd = 2.0 * (1.0 + u(rng));
      c.tau_ff = 15.0 * u(rng);
      if (k % 17 == 0) c.tau_ff = std::nan("");
      r.injectToModel(config::kCanMap.joint[j].bus, commandFrame(j, c));
    }
    r.finish();
  }
  size_t replies = 0;
  for (const rig::Tapped& t : r.toFirmware()) {
    if (t.bus >= config::kNumCanBuses) continue;
    actuator::MotorReply rep;
    ASSERT_EQ(actuator::decodeReply(t.frame, P, rep), actuator::DecodeStatus::kOk);
    ASSERT_TRUE(std::isfinite(rep.position) && std::isfinite(rep.velocity) && std::isfinite(rep.torque));
    ASSERT_TRUE(rep.position >= P.p_min && rep.position <= P.p_max);
    ++replies;
  }
  EXPECT_EQ(replies, size_t(12 * 401));
  EXPECT_FALSE(r.sim().diverged());
}

TEST(ActuatorEmulator, ImuFramesDecodeToTheModelsOrientation) {
  rig::Rig r(false);
  dyn::RobotState s;
  for (int j = 0; j < kNumJoints; ++j) s.q[j] = config::kStandJoint[j % kJointsPerLeg];
  s.position = Vec3(0, 0, 1.0);  // in the air: nothing touches
  s.orientation = Quat(Eigen::AngleAxisd(1.1, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.3, Vec3::UnitY()) *
                       Eigen::AngleAxisd(0.4, Vec3::UnitX()));
  s.omega_body = Vec3(0.5, -1.0, 2.0);
  r.sim().reset(s);
  imu::ImuAssembler as(config::kImuCan);
  int samples = 0;
  for (int k = 0; k < 5; ++k) {
    r.finish();
    const SensorData truth = r.sim().sensors();
    const auto frames = sentBy(r, k, config::kImuCan.bus);
    ASSERT_EQ(frames.size(), 3u);
    ImuSample got;
    int n = 0;
    for (const can::CanFrame& f : frames)
      if (as.push(f, got) == imu::ImuAssembler::Result::kSample) ++n;
    ASSERT_EQ(n, 1);
    ++samples;
    // 14-bit components (1/8191): the rotation agrees within 1e-3 rad.
    EXPECT_LT(got.orientation.angularDistance(truth.imu.orientation), 1e-3);
    EXPECT_LT(got.orientation.angularDistance(r.sim().truth().orientation), 1e-3);
    EXPECT_LT((got.gyro - truth.imu.gyro).norm(), 3 * config::kImuCan.gyro_range / 32767.0);
    EXPECT_LT((got.accel - truth.imu.accel).norm(), 3 * config::kImuCan.accel_range / 32767.0);
    EXPECT_EQ(got.sequence, uint32_t(k));
  }
  EXPECT_EQ(samples, 5);
  // Stopped IMU: nothing on its bus.
  r.emu().setImuFault(hil::ImuFault::kStopped);
  r.finish();
  EXPECT_TRUE(sentBy(r, 5, config::kImuCan.bus).empty());
  // NaN: a zero-norm quaternion the assembler refuses.
  r.emu().setImuFault(hil::ImuFault::kNaN);
  r.finish();
  const auto frames = sentBy(r, 6, config::kImuCan.bus);
  ASSERT_EQ(frames.size(), 3u);
  imu::ImuFramePayload pl;
  EXPECT_EQ(imu::decodeImuFrame(frames[0], config::kImuCan, pl), imu::ImuDecodeStatus::kBadQuat);
}

double bodyHeight(rig::Rig& r) { return r.sim().truth().position.z(); }

TEST(ActuatorEmulator, ModelStandsUnderAStandingPdThroughCanAndFallsInRestMode) {
  const ActuatorCommand stand = rig::standPd(80.0, 3.0);
  rig::Rig on, off;
  const double h0 = bodyHeight(on);
  ASSERT_GT(h0, 0.25);
  for (int j = 0; j < kNumJoints; ++j) {
    const int bus = config::kCanMap.joint[j].bus;
    on.injectToModel(bus, specialFrame(j, SpecialCommand::kEnterMotorMode));
  }
  for (int k = 0; k < 1000; ++k) {
    for (int j = 0; j < kNumJoints; ++j) {
      const int bus = config::kCanMap.joint[j].bus;
      on.injectToModel(bus, commandFrame(j, stand.joint[j]));
      off.injectToModel(bus, commandFrame(j, stand.joint[j]));  // never entered motor mode
    }
    on.finish();
    off.finish();
  }
  EXPECT_NEAR(bodyHeight(on), h0, 0.02);
  const Vec12 q = on.sim().truth().q;
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(q[j], config::kStandJoint[j % kJointsPerLeg], 0.1) << j;
  EXPECT_LT(on.sim().truth().qd.cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LT(bodyHeight(off), h0 - 0.08);  // REST mode: no torque, the robot sagged
}

}  // namespace
