// The start-up sequence (firmware/startup/): motor-mode entry spacing per
// bus, a missing motor named in the fault, the zero-torque hold, and the
// stand-up from a collapsed robot to the standing posture, first on a
// hand-fed IoHealth (exact timeline), then through CAN on the model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/startup/startup_sequence.hpp"
#include "tests/unit/firmware_io/frame_check.hpp"

using namespace omnileap;
using fw::StartupState;

namespace {

const config::StartupParams& SP = config::kStartup;

Vec12 standVec() {
  Vec12 q;
  for (int j = 0; j < kNumJoints; ++j) q[j] = config::kStandJoint[j % kJointsPerLeg];
  return q;
}

// Starts seq and feeds it the sample s, every motor answering and the IMU
// fresh each tick, until the stand-up begins or the sequence fails (at most
// 400 ticks).
void runToStandUp(fw::StartupSequence& seq, const SensorData& s) {
  seq.start();
  fw::IoHealth h;
  for (int64_t t = 0; t < 400 && !seq.failed() && seq.state() != StartupState::kStandUp; ++t) {
    h.tick = t;
    h.last_imu_tick = t;
    for (int64_t& r : h.last_reply_tick) r = t;
    seq.tick(h, s);
  }
}

// Hand-fed: every motor that got an enter frame answers in the next tick,
// and the joints follow q_ref exactly.
TEST(StartupSequence, ExactTimelineOnAnIdealRobot) {
  fw::StartupSequence seq;
  EXPECT_EQ(seq.state(), StartupState::kIdle);
  seq.start();
  fw::IoHealth h;
  SensorData s;
  Vec12 q_init;
  for (int j = 0; j < kNumJoints; ++j) q_init[j] = (j % 3 == 0) ? 0.1 : (j % 3 == 1 ? -1.2 : 2.6);
  s.joints.q = q_init;
  const int64_t t0 = 100;
  bool entered[kNumJoints] = {};
  std::map<int, std::vector<int64_t>> enter_ticks;  // bus -> ticks of its 0xFC frames
  int64_t t_hold = -1, t_stand = -1, t_settle = -1, t_done = -1;
  Vec12 prev_ref = q_init;
  Vec12 ref_at_fold = Vec12::Constant(NAN);
  double max_ref_step = 0.0;
  for (int64_t t = t0; t < t0 + 3000 && !seq.done(); ++t) {
    h.tick = t;
    h.last_imu_tick = t;
    for (int j = 0; j < kNumJoints; ++j)
      if (entered[j]) h.last_reply_tick[j] = t;  // replied to last tick's frames
    const fw::StartupOutput& o = seq.tick(h, s);
    ASSERT_FALSE(seq.failed()) << seq.faultText();
    for (int i = 0; i < o.n_enter; ++i) {
      entered[o.enter_joint[i]] = true;
      enter_ticks[config::kCanMap.joint[o.enter_joint[i]].bus].push_back(t);
    }
    ASSERT_TRUE(o.send_command);
    if (seq.state() == StartupState::kHold && t_hold < 0) t_hold = t;
    if (seq.state() == StartupState::kStandUp && t_stand < 0) t_stand = t;
    if (seq.state() == StartupState::kSettle && t_settle < 0) t_settle = t;
    if (seq.state() == StartupState::kDone) t_done = t;
    Vec12 ref;
    for (int j = 0; j < kNumJoints; ++j) {
      const JointCommand& c = o.command.joint[j];
      ref[j] = c.q_ref;
      if (t_stand < 0) {
        // Before the stand-up: zero torque, no stiffness.
        ASSERT_EQ(c.kp, 0.0);
        ASSERT_EQ(c.kd, 0.0);
        ASSERT_EQ(c.tau_ff, 0.0);
      } else {
        ASSERT_EQ(c.kp, SP.standup_kp);
      }
    }
    if (t_stand >= 0 && t > t_stand) max_ref_step = std::fmax(max_ref_step, (ref - prev_ref).cwiseAbs().maxCoeff());
    if (t_stand >= 0 && t == t_stand + SP.fold_ticks) ref_at_fold = ref;
    if (t_stand >= 0) {
      prev_ref = ref;
      s.joints.q = ref;  // ideal tracking
    }
  }
  // Each bus: its 3 motors at t0, t0 + spacing, t0 + 2 spacing.
  ASSERT_EQ(enter_ticks.size(), size_t(config::kNumCanBuses));
  for (auto& [bus, ticks] : enter_ticks) {
    ASSERT_EQ(ticks.size(), 3u) << bus;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(ticks[i], t0 + i * SP.enter_spacing_ticks) << bus;
  }
  // Hold starts when the last motor (entered at t0 + 2 spacing) has replied, one tick later.
  EXPECT_EQ(t_hold, t0 + 2 * SP.enter_spacing_ticks + 1);
  EXPECT_EQ(t_stand, t_hold + SP.hold_ticks);
  EXPECT_EQ(t_settle, t_stand + SP.standup_ticks);
  EXPECT_EQ(t_done, t_settle + SP.settle_ticks);
  EXPECT_EQ((seq.initialPosture() - q_init).norm(), 0.0);
  // The first segment ends exactly at the fold, every leg alike.
  Vec12 fold;
  for (int j = 0; j < kNumJoints; ++j) fold[j] = SP.fold_joint[j % kJointsPerLeg];
  EXPECT_LT((ref_at_fold - fold).cwiseAbs().maxCoeff(), 1e-12);
  // Minimum jerk: peak speed 1.875 |dq| / T per segment. Fold (0, -1.4, 2.7)
  // from (0.1, -1.2, 2.6): |dq| <= 0.2 over 750 ticks; rise to (0, -0.8, 1.6):
  // knee |dq| = 1.1 over the other 750, the largest step: 1.875 * 1.1 / 750.
  ASSERT_EQ(SP.fold_ticks, 750);
  ASSERT_EQ(SP.standup_ticks, 1500);
  EXPECT_NEAR(max_ref_step, 1.875 * 1.1 / 750.0, 1e-5);
  EXPECT_LT((s.joints.q - standVec()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(StartupSequence, InitialPostureOutsideTheLimitsIsAFaultNamingTheJoint) {
  fw::StartupSequence seq;
  seq.start();
  fw::IoHealth h;
  SensorData s;
  s.joints.q = standVec();
  s.joints.q[5] = 3.2;  // FL_knee beyond q_max 2.8
  for (int64_t t = 0; t < 400 && !seq.failed(); ++t) {
    h.tick = t;
    h.last_imu_tick = t;
    for (int64_t& r : h.last_reply_tick) r = t;
    seq.tick(h, s);
  }
  ASSERT_TRUE(seq.failed());
  EXPECT_EQ(seq.fault(), fw::StartupFault::kPostureOutOfRange);
  EXPECT_EQ(seq.faultJoint(), 5);
  EXPECT_NE(std::strstr(seq.faultText(), "FL_knee"), nullptr) << seq.faultText();
}

// A leg against its mechanical stop reads a little beyond the range: up to
// 0.05 rad is accepted, beyond it refused.
TEST(StartupSequence, AKneeRestingOnItsStopIsAcceptedWithinTheMargin) {
  for (const double over : {0.04, 0.06}) {
    fw::StartupSequence seq;
    SensorData s;
    s.joints.q = standVec();
    s.joints.q[2] = config::kRobot.limits.q_max[2] + over;  // FR_knee
    runToStandUp(seq, s);
    if (over < 0.05) {
      EXPECT_EQ(seq.state(), StartupState::kStandUp) << over << " " << seq.faultText();
    } else {
      ASSERT_TRUE(seq.failed()) << over;
      EXPECT_EQ(seq.fault(), fw::StartupFault::kPostureOutOfRange);
      EXPECT_EQ(seq.faultJoint(), 2);
    }
  }
}

// A trunk on its side (IMU rolled 90 deg) or its back (180 deg) is refused
// at the end of the hold with the tilt named; 45 deg is still upright
// enough (the controller's limit is 57 deg).
TEST(StartupSequence, ATrunkOnItsSideOrBackIsRefusedBeforeTheStandUp) {
  for (const double roll_deg : {45.0, 90.0, 180.0}) {
    fw::StartupSequence seq;
    SensorData s;
    s.joints.q = standVec();
    s.imu.orientation = Quat(Eigen::AngleAxisd(roll_deg * M_PI / 180.0, Vec3::UnitX()));
    runToStandUp(seq, s);
    if (roll_deg < 57.0) {
      EXPECT_EQ(seq.state(), StartupState::kStandUp) << roll_deg << " " << seq.faultText();
      continue;
    }
    ASSERT_TRUE(seq.failed()) << roll_deg;
    EXPECT_EQ(seq.fault(), fw::StartupFault::kNotUpright);
    EXPECT_EQ(seq.faultJoint(), -1);
    // At the end of the hold: t0 + 2 spacing + 1 + hold, before any stand-up command.
    EXPECT_EQ(seq.stateSinceTick(), 2 * SP.enter_spacing_ticks + 1 + SP.hold_ticks);
    char want[32];
    std::snprintf(want, sizeof want, "tilted %.0f deg", roll_deg);
    EXPECT_NE(std::strstr(seq.faultText(), want), nullptr) << seq.faultText();
  }
}

// Through CAN on the model.
struct StartupRig {
  rig::Rig r{false};
  fw::StartupSequence seq;
  fw::SafetySupervisor sup;
  double max_abs_tau[kNumJoints] = {};

  StartupRig() {
    // Powered-off robot on the ground, then 0.8 s with every board in REST
    // mode (no torque) so it comes to rest however it falls.
    rig::placeLyingDown(r.sim());
    for (int k = 0; k < 800; ++k) r.emu().tick();
    seq.start();
  }
  void tick() {
    r.receive();
    const fw::StartupOutput& o = seq.tick(r.io().health(), r.io().sensors());
    for (int i = 0; i < o.n_enter; ++i) r.io().sendSpecial(o.enter_joint[i], actuator::SpecialCommand::kEnterMotorMode);
    if (o.send_command) r.send(sup.filter(o.command));
    r.finish();
    const Vec12& tau = r.sim().appliedJointTorque();
    for (int j = 0; j < kNumJoints; ++j) max_abs_tau[j] = std::fmax(max_abs_tau[j], std::fabs(tau[j]));
  }
};

TEST(StartupSequence, StandsUpFromTheGroundThroughCan) {
  StartupRig R;
  const double h_start = R.r.sim().truth().position.z();
  ASSERT_LT(h_start, 0.2) << "the powered-off robot should have sunk";
  int n = 0;
  while (!R.seq.done() && !R.seq.failed() && n++ < 3000) R.tick();
  ASSERT_TRUE(R.seq.done()) << toString(R.seq.state()) << ": " << R.seq.faultText();
  // 0xFC frames: one per motor; per bus in kCanMap order, spacing apart, first at tick 0.
  std::map<int, std::vector<int64_t>> fc;
  int count = 0;
  for (const rig::Tapped& t : R.r.toModel()) {
    if (actuator::specialKind(t.frame) != actuator::SpecialCommand::kEnterMotorMode) continue;
    ++count;
    fc[t.bus].push_back(t.tick);
    EXPECT_EQ(R.r.emu().busMap().jointOf(t.bus, t.frame.id), 3 * t.bus + int(fc[t.bus].size()) - 1);
  }
  EXPECT_EQ(count, kNumJoints);
  for (auto& [bus, ticks] : fc) {
    ASSERT_EQ(ticks.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(ticks[i], int64_t(i * SP.enter_spacing_ticks)) << "bus " << bus;
  }
  for (int j = 0; j < kNumJoints; ++j) EXPECT_TRUE(R.r.emu().motorMode(j));
  // Ends standing: posture, speeds, height (the model's truth, not the firmware's view).
  const dyn::RobotState& x = R.r.sim().truth();
  EXPECT_LT((x.q - standVec()).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LT(x.qd.cwiseAbs().maxCoeff(), 0.2);
  EXPECT_GT(x.position.z(), 0.24);
  EXPECT_LT(x.position.z(), 0.31);
  EXPECT_LT(std::fabs(x.orientation.w()), 1.0 + 1e-12);
  EXPECT_GT(std::fabs(x.orientation.w()), std::cos(0.05));  // within 0.1 rad of level
  // No joint torque above the configured limits at any tick.
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_LE(R.max_abs_tau[j], config::kRobot.limits.tau_max[j % kJointsPerLeg]) << j;
  // Hand-over: the initial posture was the sunk one, far from standing.
  EXPECT_GT((R.seq.initialPosture() - standVec()).cwiseAbs().maxCoeff(), 0.2);
  rig::expectAllFramesWithinLimits(R.r);
}

TEST(StartupSequence, MissingMotorGivesAFaultNamingIt) {
  StartupRig R;
  R.r.emu().setDropReplies(7, true);  // RR_hip: bus 2, motor 2, second on its bus
  int n = 0;
  while (!R.seq.failed() && n++ < 500) R.tick();
  ASSERT_TRUE(R.seq.failed());
  EXPECT_EQ(R.seq.fault(), fw::StartupFault::kNoReply);
  EXPECT_EQ(R.seq.faultJoint(), 7);
  EXPECT_EQ(R.seq.enterTick(7), SP.enter_spacing_ticks);
  EXPECT_EQ(R.seq.stateSinceTick(), SP.enter_spacing_ticks + SP.reply_timeout_ticks + 1);
  EXPECT_NE(std::strstr(R.seq.faultText(), "RR_hip (bus 2, motor id 2)"), nullptr) << R.seq.faultText();
  EXPECT_NE(std::strstr(R.seq.faultText(), "no reply"), nullptr) << R.seq.faultText();
  // After the fault: damped frames only.
  const int64_t t_fault = R.r.tick();
  for (int k = 0; k < 5; ++k) R.tick();
  EXPECT_EQ(rig::expectDampedFrom(R.r, t_fault), 5 * 12);
  rig::expectAllFramesWithinLimits(R.r);
}

TEST(StartupSequence, NoImuBeforeTheStandUpIsAFault) {
  StartupRig R;
  R.r.emu().setImuFault(hil::ImuFault::kStopped);
  int n = 0;
  while (!R.seq.failed() && !R.seq.done() && n++ < 1000) R.tick();
  ASSERT_TRUE(R.seq.failed());
  EXPECT_EQ(R.seq.fault(), fw::StartupFault::kNoImu);
  EXPECT_EQ(R.seq.faultJoint(), -1);
  // At the end of the hold: t0 + 2 spacing + 1 + hold.
  EXPECT_EQ(R.seq.stateSinceTick(), 2 * SP.enter_spacing_ticks + 1 + SP.hold_ticks);
  EXPECT_NE(std::strstr(R.seq.faultText(), "IMU (bus 4)"), nullptr) << R.seq.faultText();
}

TEST(StartupSequence, MotorLostDuringTheStandUpIsNamed) {
  StartupRig R;
  int n = 0;
  while (R.seq.state() != StartupState::kStandUp && n++ < 1000) R.tick();
  ASSERT_EQ(R.seq.state(), StartupState::kStandUp);
  for (int k = 0; k < 300; ++k) R.tick();
  const int64_t d = R.r.tick();
  R.r.emu().setDropReplies(11, true);  // RL_knee: its last reply arrives in tick d
  while (!R.seq.failed() && n++ < 2000) R.tick();
  ASSERT_TRUE(R.seq.failed());
  EXPECT_EQ(R.seq.stateSinceTick(), d + SP.lost_timeout_ticks + 1);
  EXPECT_EQ(R.seq.faultJoint(), 11);
  EXPECT_NE(std::strstr(R.seq.faultText(), "RL_knee"), nullptr) << R.seq.faultText();
  EXPECT_NE(std::strstr(R.seq.faultText(), "replies stopped"), nullptr) << R.seq.faultText();
  rig::expectAllFramesWithinLimits(R.r);
}

}  // namespace
