// Lockstep driving of the built-in model on CAN (ActuatorEmulator::
// receiveCommandSet + step): one model tick per complete command set (one
// command frame for each of the 12 motors), whatever the order and however
// many sets are queued. The reference is the timer-driven tick(), which
// consumes everything pending: lockstep over queued sets must give the same
// model, reply for reply, as tick() fed one set at a time.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "drivers/actuator/actuator_protocol.hpp"
#include "drivers/can/inproc_bus.hpp"
#include "hil/emulator/actuator_emulator.hpp"

using namespace omnileap;
using actuator::SpecialCommand;

namespace {

const config::ActuatorProtocol& P = config::kProtocol;

// The model on the b() ends of five links; the test plays the firmware on the a() ends.
struct Bench {
  can::InProcLink link[hil::kEmuBuses] = {can::InProcLink("l0"), can::InProcLink("l1"), can::InProcLink("l2"),
                                          can::InProcLink("l3"), can::InProcLink("l4")};
  std::unique_ptr<hil::RobotSimulator> sim = std::make_unique<hil::RobotSimulator>();
  std::unique_ptr<hil::ActuatorEmulator> emu;
  Bench() {
    sim->resetStanding();
    can::CanBus* model[hil::kEmuBuses];
    for (int b = 0; b < hil::kEmuBuses; ++b) model[b] = &link[b].b();
    emu = std::make_unique<hil::ActuatorEmulator>(*sim, model);
  }
  void send(int joint, const can::CanFrame& f) { link[config::kCanMap.joint[joint].bus].a().send(f); }
  void command(int joint, const JointCommand& c) {
    can::CanFrame f;
    actuator::encodeCommand(c, P, uint8_t(config::kCanMap.joint[joint].motor_id), f);
    send(joint, f);
  }
  void special(int joint, SpecialCommand s) {
    can::CanFrame f;
    actuator::encodeSpecial(s, uint8_t(config::kCanMap.joint[joint].motor_id), f);
    send(joint, f);
  }
  // Every frame the model sent, bus by bus.
  std::vector<can::CanFrame> replies() {
    std::vector<can::CanFrame> out;
    for (auto& l : link) {
      can::CanFrame f;
      while (l.a().receive(f)) out.push_back(f);
    }
    return out;
  }
};

// A motor-space command that differs per joint and per set (inside the protocol ranges).
JointCommand setCommand(int set, int joint) {
  JointCommand c;
  c.q_ref = 0.1 * (joint % 3) - 0.05 * set;
  c.kp = 5.0 + set + 0.5 * joint;
  c.kd = 0.5 + 0.1 * set;
  c.tau_ff = 0.2 * set - 0.1;
  return c;
}

bool sameFrames(const std::vector<can::CanFrame>& a, const std::vector<can::CanFrame>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].id != b[i].id || a[i].dlc != b[i].dlc || std::memcmp(a[i].data, b[i].data, 8) != 0) return false;
  return true;
}

TEST(EmulatorLockstep, ElevenCommandsDoNotStepTheTwelfthCompletesTheSet) {
  Bench b;
  for (int j = 0; j < kNumJoints - 1; ++j) b.command(j, JointCommand{});
  EXPECT_FALSE(b.emu->receiveCommandSet());
  EXPECT_EQ(b.emu->commandsInSet(), 11);
  EXPECT_EQ(b.emu->incompleteBuses(), 1u << config::kCanMap.joint[kNumJoints - 1].bus) << "waiting on one bus";
  EXPECT_FALSE(b.emu->receiveCommandSet()) << "nothing new arrived";
  EXPECT_EQ(b.emu->ticks(), 0);
  EXPECT_TRUE(b.replies().empty()) << "no reply before the model step";

  b.command(kNumJoints - 1, JointCommand{});
  ASSERT_TRUE(b.emu->receiveCommandSet());
  b.emu->step(1e-3);
  EXPECT_EQ(b.emu->ticks(), 1);
  EXPECT_EQ(b.emu->commandsInSet(), 0) << "step() begins a new set";
  EXPECT_EQ(b.emu->incompleteBuses(), 0xFu) << "all four motor buses";
  // 12 motor replies (one per frame) + the 3 IMU frames of the tick.
  EXPECT_EQ(b.replies().size(), size_t(kNumJoints + 3));
}

TEST(EmulatorLockstep, SpecialFramesDoNotCountAsTheSetsCommand) {
  Bench b;
  for (int j = 0; j < kNumJoints; ++j) b.special(j, SpecialCommand::kEnterMotorMode);
  EXPECT_FALSE(b.emu->receiveCommandSet());
  EXPECT_EQ(b.emu->commandsInSet(), 0);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_TRUE(b.emu->motorMode(j)) << "handled on the way, as in tick()";
  for (int j = 0; j < kNumJoints; ++j) b.command(j, setCommand(1, j));
  ASSERT_TRUE(b.emu->receiveCommandSet());
  b.emu->step(1e-3);
  // Each motor got two frames (enter + command) before this step: two replies each.
  EXPECT_EQ(b.replies().size(), size_t(2 * kNumJoints + 3));
}

// The firmware ran three ticks before the emulator looked: three sets queued
// (enter frames with the first). Lockstep steps three times, each under its
// own set, exactly as tick() after each set delivered alone.
TEST(EmulatorLockstep, QueuedSetsStepOneByOneLikeTickPerSet) {
  Bench lock, ref;
  const int kSets = 3;
  for (Bench* x : {&lock, &ref})
    for (int j = 0; j < kNumJoints; ++j) x->special(j, SpecialCommand::kEnterMotorMode);
  std::vector<ActuatorCommand> ref_applied;
  std::vector<std::vector<can::CanFrame>> ref_replies;
  for (int s = 0; s < kSets; ++s) {
    // Commands in a different joint order every set: buses interleaved.
    for (int k = 0; k < kNumJoints; ++k) {
      const int j = (k * 5 + s) % kNumJoints;
      lock.command(j, setCommand(s, j));
      ref.command(j, setCommand(s, j));
    }
    ref.emu->tick(1e-3);
    ref_applied.push_back(ref.emu->appliedCommand());
    ref_replies.push_back(ref.replies());
  }
  for (int s = 0; s < kSets; ++s) {
    ASSERT_TRUE(lock.emu->receiveCommandSet()) << "set " << s;
    EXPECT_EQ(lock.emu->commandsInSet(), kNumJoints);
    lock.emu->step(1e-3);
    for (int j = 0; j < kNumJoints; ++j) {
      const JointCommand& a = lock.emu->appliedCommand().joint[j];
      const JointCommand& r = ref_applied[size_t(s)].joint[j];
      EXPECT_EQ(a.kp, r.kp) << "set " << s << " joint " << j;
      EXPECT_EQ(a.q_ref, r.q_ref) << "set " << s << " joint " << j;
      EXPECT_EQ(a.tau_ff, r.tau_ff) << "set " << s << " joint " << j;
    }
    EXPECT_TRUE(sameFrames(lock.replies(), ref_replies[size_t(s)])) << "replies of set " << s;
  }
  EXPECT_FALSE(lock.emu->receiveCommandSet()) << "no fourth set";
  EXPECT_EQ(lock.emu->ticks(), kSets);
  // And the sets really differed (the comparison above could not pass by accident).
  EXPECT_NE(ref_applied[0].joint[0].kp, ref_applied[1].joint[0].kp);
}

// A bus that is bus-off carries nothing: its motors are not waited for.
TEST(EmulatorLockstep, MotorsOfABusOffBusAreNotWaitedFor) {
  Bench b;
  b.emu->setBusOff(2);
  b.replies();
  int expected = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    b.command(j, JointCommand{});
    if (config::kCanMap.joint[j].bus != 2) ++expected;
  }
  ASSERT_TRUE(b.emu->receiveCommandSet());
  EXPECT_EQ(b.emu->commandsInSet(), expected);
  ASSERT_LT(expected, kNumJoints);
  b.emu->step(1e-3);
  EXPECT_EQ(b.emu->incompleteBuses(), 0xFu & ~(1u << 2)) << "bus 2 is not waited for";
}

}  // namespace
