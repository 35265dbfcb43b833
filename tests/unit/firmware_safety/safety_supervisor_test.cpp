// The safety supervisor (firmware/safety/) in the loop RobotIo -> emulator
// -> RobotIo: every fault reaches the damped safe state in the documented
// number of ticks, the frames after that are damped, NaN never reaches the
// wire, leaving SAFE needs clearSafe() and a healthy link, and no frame of
// any run leaves the configured limits. Plus the limiter and the
// thresholds on hand-made IoHealth snapshots.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/safety/safety_supervisor.hpp"
#include "tests/unit/firmware_io/frame_check.hpp"

using namespace omnileap;

namespace {

const int kMotorTimeout = config::kSafety.motor_reply_timeout_ticks;
const int kImuTimeout = config::kSafety.imu_timeout_ticks;

struct Loop {
  rig::Rig r;
  fw::SafetySupervisor sup;
  ActuatorCommand cmd = rig::standPd(80.0, 3.0);
  bool controller_safe = false;

  Loop() {
    r.enterAll();  // tick 0
    r.receive();   // tick 1: the first replies
    sup.arm(r.tick());
    r.send(sup.step(r.io().health(), false, cmd));
    r.finish();
    run(20);
    EXPECT_FALSE(sup.safe());
  }
  // One tick; `before_finish` runs between send and the model's tick.
  template <class F>
  void tick(F before_finish) {
    r.receive();
    r.send(sup.step(r.io().health(), controller_safe, cmd));
    before_finish();
    r.finish();
  }
  void tick() {
    tick([] {});
  }
  void run(int n) {
    for (int k = 0; k < n; ++k) tick();
  }
};

TEST(SafetySupervisor, DroppedMotorRepliesGiveSafeWithinTheTimeoutAndDampedFrames) {
  Loop L;
  const int64_t d = L.r.tick();
  // The model's replies of tick d are lost: joint 5's last reply is the one received in tick d.
  L.tick([&] { L.r.emu().setDropReplies(5, true); });
  for (int k = 1; k <= kMotorTimeout; ++k) {
    L.tick();
    ASSERT_FALSE(L.sup.safe()) << "tick " << d + k << ": age " << k << " is within the timeout";
  }
  L.tick();  // tick d + timeout + 1: age timeout + 1
  ASSERT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.safeSinceTick(), d + kMotorTimeout + 1);
  EXPECT_EQ(L.sup.firstCause(), uint32_t(fw::kFaultMotorTimeout));
  EXPECT_EQ(L.sup.faultJoint(), 5);
  L.run(30);
  EXPECT_EQ(rig::expectDampedFrom(L.r, d + kMotorTimeout + 1), 31 * 12);
  // The tick before was still the controller's command.
  const rig::Steps s = rig::steps();
  for (const rig::Tapped& t : L.r.toModel()) {
    int j;
    JointCommand c;
    if (t.tick == d + kMotorTimeout && rig::decodeTapped(L.r, t, j, c)) {
      EXPECT_NEAR(c.kp, 80.0, s.kp);
    }
  }
  rig::expectAllFramesWithinLimits(L.r);
}

TEST(SafetySupervisor, NanInTheControllerOutputNeverReachesTheBus) {
  Loop L;
  const int64_t t_nan = L.r.tick();
  L.cmd.joint[3].tau_ff = std::nan("");
  L.cmd.joint[7].q_ref = INFINITY;
  L.tick();
  EXPECT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.firstCause(), uint32_t(fw::kFaultBadCommand));
  L.run(10);
  EXPECT_EQ(rig::expectDampedFrom(L.r, t_nan), 11 * 12);
  EXPECT_GT(rig::expectAllFramesWithinLimits(L.r), 30 * 12);
}

TEST(SafetySupervisor, OutOfLimitCommandsAreClampedNotPassed) {
  Loop L;
  for (int j = 0; j < kNumJoints; ++j) {
    L.cmd.joint[j].q_ref = (j % 2) ? 9.0 : -9.0;
    L.cmd.joint[j].qd_ref = (j % 2) ? 100.0 : -100.0;
    L.cmd.joint[j].kp = 1000.0;
    L.cmd.joint[j].kd = 50.0;
    L.cmd.joint[j].tau_ff = (j % 2) ? 99.0 : -99.0;
  }
  L.run(3);
  EXPECT_FALSE(L.sup.safe());  // limits clamp; they are not a fault
  EXPECT_EQ(L.sup.lastLimitReport().clamped, 12);
  rig::expectAllFramesWithinLimits(L.r);
  // The clamped values are on the limits (not merely inside them).
  const fw::LimitReport rep = L.sup.lastLimitReport();
  (void)rep;
  ActuatorCommand c = L.cmd;
  fw::limitCommand(c);
  const config::JointLimits& lim = config::kRobot.limits;
  for (int j = 0; j < kNumJoints; ++j) {
    const int k = j % kJointsPerLeg;
    EXPECT_EQ(c.joint[j].q_ref, (j % 2) ? lim.q_max[k] : lim.q_min[k]);
    EXPECT_EQ(c.joint[j].tau_ff, (j % 2) ? lim.tau_max[k] : -lim.tau_max[k]);
    EXPECT_EQ(c.joint[j].kp, config::kSafety.kp_max);
    EXPECT_EQ(c.joint[j].kd, config::kSafety.kd_max);
    EXPECT_EQ(std::fabs(c.joint[j].qd_ref), lim.qd_max[k]);
    EXPECT_TRUE(fw::withinLimits(j, c.joint[j]));
  }
}

TEST(SafetySupervisor, CorruptRepliesAreCountedAndOneLostTickIsTolerated) {
  Loop L;
  L.tick([&] { L.r.emu().corruptNextReplies(1, 3); });
  L.run(20);
  EXPECT_EQ(L.r.io().counters(1).malformed, 3u);
  EXPECT_FALSE(L.sup.safe());
  // Corrupt every reply of bus 1 from now on: a motor timeout.
  const int64_t d = L.r.tick();
  L.tick([&] { L.r.emu().corruptNextReplies(1, 1000000); });
  L.run(kMotorTimeout + 1);
  EXPECT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.safeSinceTick(), d + kMotorTimeout + 1);
  EXPECT_EQ(L.sup.faultJoint(), 3);  // the first joint of bus 1
  EXPECT_GT(L.r.io().counters(1).malformed, 3u);
  rig::expectAllFramesWithinLimits(L.r);
}

TEST(SafetySupervisor, StoppedImuGivesSafeAfterTheImuTimeout) {
  Loop L;
  const int64_t d = L.r.tick();
  L.tick([&] { L.r.emu().setImuFault(hil::ImuFault::kStopped); });
  L.run(kImuTimeout);
  EXPECT_FALSE(L.sup.safe());
  L.tick();
  EXPECT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.safeSinceTick(), d + kImuTimeout + 1);
  EXPECT_EQ(L.sup.firstCause(), uint32_t(fw::kFaultImuStale));
  L.run(5);
  rig::expectDampedFrom(L.r, d + kImuTimeout + 1);
  rig::expectAllFramesWithinLimits(L.r);
}

TEST(SafetySupervisor, NanImuIsRefusedOnTheWireAndGoesStale) {
  Loop L;
  const int64_t d = L.r.tick();
  L.tick([&] { L.r.emu().setImuFault(hil::ImuFault::kNaN); });
  L.run(kImuTimeout + 1);
  EXPECT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.safeSinceTick(), d + kImuTimeout + 1);
  EXPECT_EQ(L.sup.firstCause(), uint32_t(fw::kFaultImuStale));
  EXPECT_EQ(L.r.io().counters(config::kImuCan.bus).malformed, uint64_t(kImuTimeout + 1));
  EXPECT_TRUE(L.r.io().sensors().imu.orientation.coeffs().allFinite());
  rig::expectAllFramesWithinLimits(L.r);
}

TEST(SafetySupervisor, SaturatedImuIsImplausibleAtOnce) {
  Loop L;
  const int64_t d = L.r.tick();
  L.tick([&] { L.r.emu().setImuFault(hil::ImuFault::kSaturated); });
  EXPECT_FALSE(L.sup.safe());
  L.tick();  // the sample sent in tick d arrives in tick d + 1
  EXPECT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.safeSinceTick(), d + 1);
  EXPECT_EQ(L.sup.firstCause(), uint32_t(fw::kFaultImuImplausible));
  rig::expectAllFramesWithinLimits(L.r);
}

TEST(SafetySupervisor, BusOffErrorFrameGivesSafeInTheTickItArrives) {
  Loop L;
  const int64_t d = L.r.tick();
  L.tick([&] { L.r.emu().setBusOff(2); });
  EXPECT_FALSE(L.sup.safe());
  L.tick();
  EXPECT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.safeSinceTick(), d + 1);
  EXPECT_TRUE(L.sup.firstCause() & fw::kFaultBusOff);
  EXPECT_EQ(L.sup.faultBus(), 2);
  L.run(10);
  rig::expectDampedFrom(L.r, d + 1);
  rig::expectAllFramesWithinLimits(L.r);
}

TEST(SafetySupervisor, ControllerSafeStatusGivesSafeInTheSameTick) {
  Loop L;
  const int64_t t = L.r.tick();
  L.controller_safe = true;
  L.tick();
  EXPECT_TRUE(L.sup.safe());
  EXPECT_EQ(L.sup.safeSinceTick(), t);
  EXPECT_EQ(L.sup.firstCause(), uint32_t(fw::kFaultControllerSafe));
  L.run(3);
  EXPECT_EQ(rig::expectDampedFrom(L.r, t), 4 * 12);
  rig::expectAllFramesWithinLimits(L.r);
}

TEST(SafetySupervisor, LeavingSafeNeedsTheExplicitCallAndAHealthyLink) {
  Loop L;
  L.tick([&] { L.r.emu().setBusOff(0); });
  L.run(3);
  ASSERT_TRUE(L.sup.safe());
  // Fault still present: refused.
  L.r.receive();
  EXPECT_FALSE(L.sup.clearSafe(L.r.io().health(), false));
  L.r.send(L.sup.step(L.r.io().health(), false, L.cmd));
  L.r.emu().clearBusOff(0);
  L.r.finish();
  // The restart frame clears the bus-off latch, and bus 0's motors answer
  // again from the next frames on; the link is healthy after that.
  L.run(3);
  L.r.receive();
  EXPECT_EQ(L.sup.faults(L.r.io().health(), false), uint32_t(fw::kFaultNone));
  // Healthy, but SAFE is latched: without clearSafe nothing changes.
  L.r.send(L.sup.step(L.r.io().health(), false, L.cmd));
  L.r.finish();
  L.run(100);
  EXPECT_TRUE(L.sup.safe());
  const int64_t t_clear = L.r.tick();
  EXPECT_EQ(rig::expectDampedFrom(L.r, t_clear - 100), 100 * 12);
  // A controller still in SAFE keeps it refused.
  L.r.receive();
  EXPECT_FALSE(L.sup.clearSafe(L.r.io().health(), true));
  EXPECT_TRUE(L.sup.clearSafe(L.r.io().health(), false));
  EXPECT_FALSE(L.sup.safe());
  EXPECT_EQ(L.sup.safeCauses(), 0u);
  L.r.send(L.sup.step(L.r.io().health(), false, L.cmd));
  L.r.finish();
  // The controller's frames flow again.
  const rig::Steps s = rig::steps();
  int n = 0;
  for (const rig::Tapped& t : L.r.toModel()) {
    int j;
    JointCommand c;
    if (t.tick == t_clear && rig::decodeTapped(L.r, t, j, c)) {
      EXPECT_NEAR(c.kp, 80.0, s.kp);
      ++n;
    }
  }
  EXPECT_EQ(n, 12);
  rig::expectAllFramesWithinLimits(L.r);
}

// Thresholds on hand-made snapshots.
fw::IoHealth healthyAt(int64_t tick) {
  fw::IoHealth h;
  h.tick = tick;
  for (int64_t& t : h.last_reply_tick) t = tick;
  h.last_imu_tick = tick;
  h.imu.accel = Vec3(0, 0, 9.81);
  return h;
}

TEST(SafetySupervisorThresholds, WatchdogsAreOffUntilArmedAndCountFromTheArmTick) {
  fw::SafetySupervisor sup;
  fw::IoHealth h;  // nothing ever received
  h.tick = 1000;
  EXPECT_EQ(sup.faults(h, false), uint32_t(fw::kFaultNone));
  sup.arm(1000);
  h.tick = 1000 + kMotorTimeout;
  EXPECT_EQ(sup.faults(h, false), uint32_t(fw::kFaultNone));
  h.tick = 1000 + kMotorTimeout + 1;
  EXPECT_TRUE(sup.faults(h, false) & fw::kFaultMotorTimeout);
  EXPECT_TRUE(sup.faults(h, false) & fw::kFaultImuStale);
  // Bus-off is checked even before arm().
  fw::SafetySupervisor un;
  fw::IoHealth b = healthyAt(5);
  b.bus_off[3] = true;
  EXPECT_EQ(un.faults(b, false), uint32_t(fw::kFaultBusOff));
}

TEST(SafetySupervisorThresholds, ImuPlausibilityLimits) {
  fw::SafetySupervisor sup;
  sup.arm(0);
  fw::IoHealth h = healthyAt(10);
  EXPECT_EQ(sup.faults(h, false), uint32_t(fw::kFaultNone));
  h.imu.gyro.x() = config::kSafety.imu.max_gyro * 0.99;
  EXPECT_EQ(sup.faults(h, false), uint32_t(fw::kFaultNone));
  h.imu.gyro.x() = config::kSafety.imu.max_gyro * 1.01;
  EXPECT_EQ(sup.faults(h, false), uint32_t(fw::kFaultImuImplausible));
  h = healthyAt(10);
  h.imu.accel.z() = -config::kSafety.imu.max_accel * 1.01;
  // The accelerometer's saturation is a fault only once it persists.
  EXPECT_EQ(sup.faults(h, false), config::kSafety.imu.accel_over_samples > 1 ? uint32_t(fw::kFaultNone)
                                                                               : uint32_t(fw::kFaultImuImplausible));
  h = healthyAt(10);
  h.imu.orientation.coeffs() *= 1.0 + 2.0 * config::kSafety.imu.max_quat_norm_error;
  EXPECT_EQ(sup.faults(h, false), uint32_t(fw::kFaultImuImplausible));
  h = healthyAt(10);
  h.imu.gyro.y() = std::nan("");
  EXPECT_EQ(sup.faults(h, false), uint32_t(fw::kFaultImuImplausible));
}

// A touchdown impact: the accelerometer beyond its range for fewer than
// accel_over_samples consecutive samples, then back, is not a fault, and a
// sample in range starts the count again; a run of accel_over_samples is.
// A sample re-read in the next tick (no new IMU frame) is not counted twice.
TEST(SafetySupervisorThresholds, AccelerometerSaturationIsAFaultOnlyWhenItPersists) {
  const int n = config::kSafety.imu.accel_over_samples;
  ASSERT_GE(n, 2);
  const double over = config::kSafety.imu.max_accel * 1.01;
  fw::SafetySupervisor sup;
  sup.arm(0);
  int64_t tick = 10;
  auto feed = [&](double az, bool new_sample) {
    fw::IoHealth h = healthyAt(tick);
    if (!new_sample) h.last_imu_tick = tick - 1;
    h.imu.accel.z() = az;
    ++tick;
    return sup.update(h, false);
  };
  for (int k = 0; k < n - 1; ++k) EXPECT_EQ(feed(over, true), uint32_t(fw::kFaultNone)) << k;
  EXPECT_EQ(feed(9.81, true), uint32_t(fw::kFaultNone));
  for (int k = 0; k < n - 1; ++k) EXPECT_EQ(feed(over, true), uint32_t(fw::kFaultNone)) << k;
  EXPECT_FALSE(sup.safe());
  // The same (last) sample again: still n - 1 samples over.
  EXPECT_EQ(feed(over, false), uint32_t(fw::kFaultNone));
  EXPECT_FALSE(sup.safe());
  EXPECT_EQ(feed(over, true), uint32_t(fw::kFaultImuImplausible));
  EXPECT_TRUE(sup.safe());
  EXPECT_EQ(sup.firstCause(), uint32_t(fw::kFaultImuImplausible));
}

TEST(CommandLimiter, NonFiniteJointsBecomeTheDampedJointAndTheRestIsUntouched) {
  ActuatorCommand c = rig::standPd(50.0, 1.0);
  c.joint[2].kd = std::nan("");
  c.joint[6].qd_ref = -INFINITY;
  const fw::LimitReport rep = fw::limitCommand(c);
  EXPECT_EQ(rep.non_finite, 2);
  EXPECT_EQ(rep.clamped, 0);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_TRUE(fw::withinLimits(j, c.joint[j])) << j;
    if (j == 2 || j == 6) {
      EXPECT_EQ(c.joint[j].kp, 0.0);
      EXPECT_EQ(c.joint[j].tau_ff, 0.0);
      EXPECT_EQ(c.joint[j].kd, config::kSafety.safe_kd);
    } else {
      EXPECT_EQ(c.joint[j].kp, 50.0);
      EXPECT_EQ(c.joint[j].q_ref, config::kStandJoint[j % kJointsPerLeg]);
    }
  }
  // The damped command itself is inside the limits (knee q_ref clamped up to q_min).
  ActuatorCommand d;
  fw::dampedCommand(d);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_TRUE(fw::withinLimits(j, d.joint[j])) << j;
  EXPECT_EQ(d.joint[2].q_ref, config::kRobot.limits.q_min[config::kKnee]);
}

}  // namespace
