// The firmware's stage table as FirmwareApp runs it: the controller split
// into estimate, plan and control stages, in that order, every tick; and when
// estimate reports the controller SAFE (an implausible IMU, injected on the
// emulated bus), plan is skipped from that tick on while control still runs
// and the damped command (kp = 0, tau = 0, kd > 0) reaches the motors.
// (The emulator's saturated-IMU fault is caught earlier, by RobotIo's
// plausibility check and the supervisor, so a tilt is used here.)
#include <gtest/gtest.h>

#include <cstring>

#include "firmware/app/firmware_app.hpp"
#include "firmware/app/run_loop.hpp"
#include "hil/emulator/inproc_robot.hpp"
#include "platform/clock.hpp"

using namespace omnileap;

namespace {

struct Rig {
  hil::InProcRobot robot;  // the model behind the emulated boards, standing
  platform::MonotonicClock clock;  // stage timing only: the controller runs on tick * 1 ms
};

void step(Rig& rig, fw::FirmwareApp& app, int64_t& ideal) {
  ideal = app.tick(ideal);
  rig.robot.emu.tick(1e-3);
}

TEST(FirmwareStages, TableOrderIsCanRxEstimatePlanControlSafetyCanTxLogMonitor) {
  static Rig rig;
  rig.robot.sim.resetStanding();
  fw::AppConfig cfg;
  cfg.startup.hold_ticks = 5;
  static fw::FirmwareApp app(rig.robot.fw_side, rig.clock, cfg);
  const char* want[] = {"can_rx", "estimate", "plan", "control", "safety", "can_tx", "log", "monitor"};
  ASSERT_EQ(app.scheduler().stageCount(), 8);
  for (int i = 0; i < 8; ++i) EXPECT_STREQ(app.scheduler().stage(i).name, want[i]) << i;
  // Only the two logging stages may be skipped after an overrun.
  for (int i = 0; i < 8; ++i) EXPECT_EQ(app.scheduler().stage(i).skippable(), i >= 6) << want[i];
}

TEST(FirmwareStages, SafeEstimateSkipsPlanButControlStillSendsDamping) {
  static Rig rig;
  rig.robot.sim.resetStanding();
  fw::AppConfig cfg;
  cfg.startup.hold_ticks = 5;
  static fw::FirmwareApp app(rig.robot.fw_side, rig.clock, cfg);
  int64_t ideal = rig.clock.now_ns();
  int n = 0;
  while (app.mode() != fw::AppMode::kRun && n < 5000) {
    step(rig, app, ideal);
    ++n;
  }
  ASSERT_EQ(app.mode(), fw::AppMode::kRun) << "start-up did not hand over in 5 s";
  for (int i = 0; i < 200; ++i) step(rig, app, ideal);  // stand 0.2 s
  ASSERT_EQ(app.controller().status().phase, jump::Phase::kStand);
  EXPECT_EQ(app.plansSkipped(), 0);

  const fw::Scheduler& s = app.scheduler();
  const uint64_t plan0 = s.stageWork(fw::kStagePlan).count;
  const uint64_t ctrl0 = s.stageWork(fw::kStageControl).count;
  const uint64_t est0 = s.stageWork(fw::kStageEstimate).count;

  // The body rolled 90 degrees (the model placed on its side, at rest): the
  // IMU frames stay well-formed, so only the controller's input guard (its
  // tilt check, in the estimate stage) can see it and go SAFE.
  dyn::RobotState x = rig.robot.sim.truth();
  x.orientation = Quat(Eigen::AngleAxisd(1.5707963267948966, Vec3::UnitX())) * x.orientation;
  x.omega_body.setZero();
  x.v_body.setZero();
  rig.robot.sim.reset(x);
  int safe_at = -1;
  for (int i = 0; i < 50; ++i) {
    step(rig, app, ideal);
    if (safe_at < 0 && app.controller().status().phase == jump::Phase::kSafe) safe_at = i;
  }
  ASSERT_GE(safe_at, 0) << "the controller never went SAFE on a saturated IMU";
  // Every stage ran on every one of the 50 ticks...
  EXPECT_EQ(s.stageWork(fw::kStageEstimate).count - est0, 50u);
  EXPECT_EQ(s.stageWork(fw::kStagePlan).count - plan0, 50u);
  EXPECT_EQ(s.stageWork(fw::kStageControl).count - ctrl0, 50u);
  // ...but plan did nothing from the SAFE tick on (that tick included).
  EXPECT_EQ(app.plansSkipped(), 50 - safe_at);
  EXPECT_EQ(app.controller().status().phase, jump::Phase::kSafe);
  // And what the motors got was damping.
  const ActuatorCommand& c = rig.robot.emu.appliedCommand();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(c.joint[j].kp, 0.0) << j;
    // 0 N m goes out as the 12-bit code nearest zero over +-18 N m, which
    // decodes to -18/4095 N m: allow one code step (36/4095).
    EXPECT_NEAR(c.joint[j].tau_ff, 0.0, 36.0 / 4095.0) << j;
    EXPECT_GT(c.joint[j].kd, 0.0) << j;
  }
}

}  // namespace
