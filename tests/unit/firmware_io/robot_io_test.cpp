// RobotIo (firmware/io/robot_io.hpp) against the emulated robot: the
// decoded joint state and IMU equal the model's within one quantisation
// step, malformed frames are counted and dropped, per-motor last-reply
// ticks, tx-full counting, bus-off latching and the frame order of send().
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "drivers/can/can_error.hpp"
#include "tests/unit/firmware_io/fw_rig.hpp"

using namespace omnileap;

namespace {

const config::ActuatorProtocol& P = config::kProtocol;
const double kPosStep = actuator::quantStep(P.p_min, P.p_max, actuator::kPosBits);
const double kVelStep = actuator::quantStep(P.v_min, P.v_max, actuator::kVelBits);
const double kTauStep = actuator::quantStep(P.t_min, P.t_max, actuator::kTorqueBits);

TEST(RobotIo, RoundTripReproducesTheModelsJointStateWithinOneStep) {
  rig::Rig r;
  r.enterAll();
  ActuatorCommand c = rig::standPd(80.0, 3.0);
  c.joint[1].q_ref = -0.5;  // make something move
  c.joint[8].q_ref = 2.0;
  for (int k = 0; k < 200; ++k) {
    SensorData model = r.sim().sensors();  // what the replies of the last tick carry
    const fw::RxReport rx = r.receive();
    ASSERT_EQ(rx.replies, 12);
    ASSERT_EQ(rx.imu_samples, 1);
    ASSERT_EQ(rx.malformed, 0);
    const SensorData& got = r.io().sensors();
    for (int j = 0; j < kNumJoints; ++j) {
      ASSERT_LE(std::fabs(got.joints.q[j] - model.joints.q[j]), kPosStep) << "tick " << k << " joint " << j;
      ASSERT_LE(std::fabs(got.joints.qd[j] - model.joints.qd[j]), kVelStep) << "tick " << k << " joint " << j;
      // The torque field spans only [t_min, t_max] (+-18 N m) while a knee
      // can make 28 N m: readings beyond the field saturate on the wire
      // (kCanMap has extra_ratio 1, identity map).
      const double tau_wire = std::fmin(std::fmax(model.joints.tau[j], P.t_min), P.t_max);
      ASSERT_LE(std::fabs(got.joints.tau[j] - tau_wire), kTauStep) << "tick " << k << " joint " << j;
      ASSERT_EQ(r.io().lastReplyTick(j), r.tick());
    }
    ASSERT_LT(got.imu.orientation.angularDistance(model.imu.orientation), 1e-3);
    ASSERT_EQ(r.io().lastImuTick(), r.tick());
    ASSERT_DOUBLE_EQ(got.time, double(r.tick()) * 1e-3);
    const fw::TxReport tx = r.send(c);
    ASSERT_EQ(tx.sent, 12);
    r.finish();
  }
  // The moved joints did move: the comparison above covered real motion.
  EXPECT_GT(r.sim().sensors().joints.q[1], -0.6);
}

TEST(RobotIo, SevenByteRepliesOfTheNewerFirmwareDecodeAlike) {
  hil::EmulatorConfig ecfg;
  ecfg.reply_with_vbus = true;
  rig::Rig r(true, ecfg);
  r.enterAll();
  const SensorData model = r.sim().sensors();
  const fw::RxReport rx = r.receive();
  EXPECT_EQ(rx.replies, 12);
  EXPECT_EQ(rx.malformed, 0);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_LE(std::fabs(r.io().sensors().joints.q[j] - model.joints.q[j]), kPosStep);
  int seven = 0;
  for (const rig::Tapped& t : r.toFirmware()) seven += (t.bus < config::kNumCanBuses && t.frame.dlc == 7) ? 1 : 0;
  EXPECT_EQ(seven, 12);
}

TEST(RobotIo, MalformedFramesAreCountedAndDroppedNeverTrusted) {
  rig::Rig r;
  r.enterAll();
  r.receive();
  const Vec12 q_before = r.io().sensors().joints.q;
  // Bus 2: a reply with 3 bytes, a reply from motor 9 (no such motor), a
  // reply with 8 bytes; unknown IDs (0x555, extended, remote) are ignored.
  can::CanFrame f;
  f.id = P.master_id;
  f.dlc = 3;
  f.data[0] = 1;
  r.injectToFirmware(2, f);
  actuator::MotorReply mr;
  mr.motor_id = 9;
  actuator::encodeReply(mr, P, false, f);
  r.injectToFirmware(2, f);
  actuator::encodeReply(mr, P, false, f);
  f.data[0] = 1;
  f.dlc = 8;
  r.injectToFirmware(2, f);
  can::CanFrame other;
  other.id = 0x555;
  other.dlc = 2;
  r.injectToFirmware(2, other);
  other.extended = true;
  r.injectToFirmware(2, other);
  other.extended = false;
  other.rtr = true;
  other.id = 0;
  r.injectToFirmware(2, other);
  // IMU bus: an accel frame of the wrong length and a zero quaternion.
  can::CanFrame imu;
  imu.id = config::kImuCan.accel_id;
  imu.dlc = 4;
  r.injectToFirmware(config::kImuCan.bus, imu);
  imu.id = config::kImuCan.quat_id;
  imu.dlc = 8;
  r.injectToFirmware(config::kImuCan.bus, imu);
  const fw::RxReport rx = r.receive();
  EXPECT_EQ(rx.malformed, 5);
  EXPECT_EQ(r.io().counters(2).malformed, 3u);
  EXPECT_EQ(r.io().counters(2).unknown, 3u);
  EXPECT_EQ(r.io().counters(config::kImuCan.bus).malformed, 2u);
  for (int b : {0, 1, 3}) EXPECT_EQ(r.io().counters(b).malformed, 0u) << b;
  // Bus 2's joints kept their last good values.
  for (int j = 6; j < 9; ++j) EXPECT_EQ(r.io().sensors().joints.q[j], q_before[j]);

  // Emulator-side corruption: the next 2 replies of bus 3 go out with DLC 3.
  r.send(rig::standPd(80.0, 3.0));
  r.emu().corruptNextReplies(3, 2);
  r.finish();
  const int64_t t = r.tick();
  const fw::RxReport rx2 = r.receive();
  EXPECT_EQ(rx2.malformed, 2);
  EXPECT_EQ(rx2.replies, 10);
  EXPECT_EQ(r.io().counters(3).malformed, 2u);
  // Bus 3 carries joints 9, 10, 11 in that order: the first two were corrupted.
  EXPECT_LT(r.io().lastReplyTick(9), t);
  EXPECT_LT(r.io().lastReplyTick(10), t);
  EXPECT_EQ(r.io().lastReplyTick(11), t);
}

TEST(RobotIo, RandomFramesNeverCrashAndNeverMakeNonFiniteSensors) {
  rig::Rig r;
  std::mt19937 rng(11);
  uint64_t malformed = 0;
  for (int k = 0; k < 2000; ++k) {
    can::CanFrame f;
    f.id = (rng() % 3 == 0) ? P.master_id : (rng() % 2 ? 0x100u + rng() % 3 : rng() & 0x7FFu);
    f.dlc = uint8_t(rng() % 9);
    f.rtr = rng() % 16 == 0;
    for (uint8_t& b : f.data) b = uint8_t(rng());
    r.injectToFirmware(int(rng() % fw::kIoBuses), f);
    if (k % 40 == 39) {
      const fw::RxReport rx = r.receive();
      malformed += uint64_t(rx.malformed);
      ASSERT_TRUE(r.io().sensors().joints.q.allFinite());
      ASSERT_TRUE(r.io().sensors().joints.qd.allFinite());
      ASSERT_TRUE(r.io().sensors().joints.tau.allFinite());
      ASSERT_TRUE(r.io().sensors().imu.orientation.coeffs().allFinite());
    }
  }
  uint64_t counted = 0, total = 0;
  for (int b = 0; b < fw::kIoBuses; ++b) {
    counted += r.io().counters(b).malformed;
    total += r.io().counters(b).rx_frames;
  }
  EXPECT_EQ(counted, malformed);
  EXPECT_EQ(total, 2000u);
  EXPECT_GT(malformed, 100u);  // the generator does hit the malformed paths
}

TEST(RobotIo, LastReplyTickPerMotor) {
  rig::Rig r;
  r.enterAll();  // tick 0
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(r.io().lastReplyTick(j), -1);  // nothing received yet
  const ActuatorCommand c = rig::standPd(80.0, 3.0);
  for (int k = 1; k < 20; ++k) {
    r.receive();
    r.send(c);
    if (k == 9) r.emu().setDropReplies(4, true);  // replies of the model's 10th tick are lost
    r.finish();
  }
  r.receive();  // tick 20
  // Replies sent during tick k arrive at tick k + 1: joint 4's last came in
  // at tick 9 (the answer to tick 8's frame); everyone else's at tick 20.
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(r.io().lastReplyTick(j), j == 4 ? 9 : 20) << j;
  EXPECT_EQ(r.io().health().tick, 20);
}

TEST(RobotIo, CountsTxFullWhenTheBusQueueIsFull) {
  rig::Rig r;
  // Nothing drains RobotIo's buses: each motor bus queue holds
  // can::kInProcQueueCapacity = 64 frames, 3 per send().
  const ActuatorCommand c = rig::standPd(10.0, 1.0);
  int sent = 0, full = 0;
  for (int k = 0; k < 22; ++k) {
    const fw::TxReport t = r.send(c);
    sent += t.sent;
    full += t.tx_full;
  }
  // 21 sends fill 63 slots per bus, the 22nd fits one frame per bus.
  EXPECT_EQ(sent, 4 * 64);
  EXPECT_EQ(full, 4 * 2);
  for (int b = 0; b < config::kNumCanBuses; ++b) {
    EXPECT_EQ(r.io().counters(b).tx_full, 2u);
    EXPECT_EQ(r.io().counters(b).tx_frames, 64u);
  }
}

TEST(RobotIo, SendPutsEachJointOnItsBusWithItsMotorId) {
  rig::Rig r;
  ActuatorCommand c;
  for (int j = 0; j < kNumJoints; ++j) c.joint[j].tau_ff = 0.5 * double(j) - 3.0;  // tells the joints apart
  r.send(c);
  r.finish();
  ASSERT_EQ(r.toModel().size(), 12u);
  for (const rig::Tapped& t : r.toModel()) {
    const int j = r.io().busMap().jointOf(t.bus, t.frame.id);
    ASSERT_GE(j, 0);
    EXPECT_EQ(j / kJointsPerLeg, t.bus);  // one leg per bus (kCanMap)
    JointCommand got;
    ASSERT_TRUE(actuator::decodeCommand(t.frame, P, got));
    EXPECT_NEAR(got.tau_ff, c.joint[j].tau_ff, kTauStep);
  }
}

TEST(RobotIo, SendGoesRoundRobinOverTheBuses) {
  // All four motor-bus slots on one link, so the receiving end sees the
  // global send order: joint k of every leg's bus, k = abad, hip, knee.
  can::InProcLink link("one");
  can::CanBus* buses[fw::kIoBuses] = {&link.a(), &link.a(), &link.a(), &link.a(), nullptr};
  fw::RobotIo io(buses);
  ActuatorCommand c;
  for (int j = 0; j < kNumJoints; ++j) c.joint[j].tau_ff = double(j);  // tau_ff tells the joints apart
  const fw::TxReport t = io.send(c);
  EXPECT_EQ(t.sent, 12);
  const int expected[kNumJoints] = {0, 3, 6, 9, 1, 4, 7, 10, 2, 5, 8, 11};
  for (int i = 0; i < kNumJoints; ++i) {
    can::CanFrame f;
    ASSERT_TRUE(link.b().receive(f));
    JointCommand got;
    ASSERT_TRUE(actuator::decodeCommand(f, P, got));
    EXPECT_NEAR(got.tau_ff, double(expected[i]), kTauStep) << "frame " << i;
    EXPECT_EQ(f.id, config::kCanMap.joint[expected[i]].motor_id);
  }
}

TEST(RobotIo, BusOffLatchesUntilRestart) {
  rig::Rig r;
  r.emu().setBusOff(1);
  r.finish();
  r.receive();
  EXPECT_TRUE(r.io().busOff(1));
  EXPECT_FALSE(r.io().busOff(0));
  EXPECT_EQ(r.io().counters(1).error_frames, 1u);
  r.finish();
  r.receive();
  EXPECT_TRUE(r.io().busOff(1));  // latched
  r.emu().clearBusOff(1);
  r.finish();
  r.receive();
  EXPECT_FALSE(r.io().busOff(1));
  // A down interface (a vanished adapter, a stopped interface) is unusable
  // too, and named as lost, not as bus-off.
  r.firmwareEnd(2).setDown(true);
  r.receive();
  EXPECT_TRUE(r.io().busLost(2));
  EXPECT_FALSE(r.io().busOff(2));
  EXPECT_FALSE(r.io().busLost(1));
}

}  // namespace
