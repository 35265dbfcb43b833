// The jump program against the safe state, on the built-in model behind the
// emulated boards (hil/emulator): with no fault one jump is issued and
// lands; with the IMU stopped while standing the supervisor's IMU watchdog
// holds the safe state and the program issues nothing (the dwell never
// completes); with the IMU stopped in flight the controller's time-scheduled
// phases still pass LANDING -> STAND (its own count says 1), but the jump
// did not land: FirmwareApp::jumpsLanded stays 0, and nothing more is issued.
#include <gtest/gtest.h>

#include "firmware/app/firmware_app.hpp"
#include "hil/emulator/inproc_robot.hpp"
#include "platform/clock.hpp"

using namespace omnileap;

namespace {

struct Rig {
  hil::InProcRobot robot;
  platform::MonotonicClock clock;  // stage timing only: the controller runs on tick * 1 ms
  int64_t ideal = 0;
};

fw::AppConfig programConfig(const char* text) {
  fw::AppConfig cfg;
  char err[256];
  EXPECT_TRUE(fw::parseJumpProgram(text, cfg.program, err, sizeof err)) << err;
  cfg.program.dwell_s = 0.5;
  cfg.startup.hold_ticks = 5;  // the model starts standing (as omnileap-fw-sim --sim)
#if defined(__SANITIZE_ADDRESS__)
  // The stage budgets are timed on the real clock: under ASan + UBSan on a
  // loaded machine the instrumented control stage overran 3 ticks in a row
  // (safe state, no landing). Timing is not what these tests check, so there
  // overruns are only counted (omnileap-fw --no-overrun-safe).
  cfg.overrun_safe = false;
#endif
  return cfg;
}

void step(Rig& rig, fw::FirmwareApp& app) {
  rig.ideal = app.tick(rig.ideal);
  rig.robot.emu.tick(1e-3);
}

// Ticks until the start-up has handed over to the controller.
void runStartup(Rig& rig, fw::FirmwareApp& app) {
  rig.ideal = rig.clock.now_ns();
  for (int n = 0; n < 5000 && app.mode() != fw::AppMode::kRun; ++n) step(rig, app);
  ASSERT_EQ(app.mode(), fw::AppMode::kRun) << "start-up did not hand over in 5 s";
}

void runTicks(Rig& rig, fw::FirmwareApp& app, int n) {
  for (int i = 0; i < n; ++i) step(rig, app);
}

TEST(ProgramSafeState, WithoutAFaultTheJumpLands) {
  static Rig rig;
  static fw::FirmwareApp app(rig.robot.fw_side, rig.clock, programConfig("0:0.1"));
  runStartup(rig, app);
  runTicks(rig, app, 3000);  // 0.5 s dwell + prepare, push, flight, landing + stand
  EXPECT_FALSE(app.supervisor().safe());
  EXPECT_EQ(app.jumpsIssued(), 1);
  EXPECT_EQ(app.controller().status().jumps_started, 1);
  EXPECT_EQ(app.controller().status().jumps_landed, 1);
  EXPECT_EQ(app.jumpsLanded(), 1);
  fw::AppStatus s;
  app.readStatus(s);
  EXPECT_EQ(s.jumps_landed, 1);
}

TEST(ProgramSafeState, ImuStoppedInStandPausesTheProgram) {
  static Rig rig;
  static fw::FirmwareApp app(rig.robot.fw_side, rig.clock, programConfig("0:0.1,90:0.1"));
  runStartup(rig, app);
  runTicks(rig, app, 100);  // standing, inside the 0.5 s dwell
  ASSERT_EQ(app.controller().status().phase, jump::Phase::kStand);
  ASSERT_EQ(app.jumpsIssued(), 0);
  rig.robot.emu.setImuFault(hil::ImuFault::kStopped);
  runTicks(rig, app, 3000);  // 6 dwells
  EXPECT_TRUE(app.supervisor().safe());
  EXPECT_EQ(app.jumpsIssued(), 0);
  EXPECT_EQ(app.controller().status().jumps_started, 0);
  EXPECT_EQ(app.jumpsLanded(), 0);
}

TEST(ProgramSafeState, ImuStoppedInFlightIsNotALanding) {
  static Rig rig;
  static fw::FirmwareApp app(rig.robot.fw_side, rig.clock, programConfig("0:0.1,90:0.1"));
  runStartup(rig, app);
  int n = 0;
  while (app.controller().status().phase != jump::Phase::kFlight && n < 3000) {
    step(rig, app);
    ++n;
  }
  ASSERT_EQ(app.controller().status().phase, jump::Phase::kFlight) << "no flight within 3 s";
  ASSERT_EQ(app.jumpsIssued(), 1);
  rig.robot.emu.setImuFault(hil::ImuFault::kStopped);
  runTicks(rig, app, 3000);
  EXPECT_TRUE(app.supervisor().safe());
  EXPECT_EQ(app.jumpsLanded(), 0);
  EXPECT_EQ(app.jumpsIssued(), 1);  // the second jump is never issued
  EXPECT_EQ(app.controller().status().jumps_started, 1);
  fw::AppStatus s;
  app.readStatus(s);
  EXPECT_EQ(s.jumps_landed, 0);
  // What the controller's schedule says, for the record: a LANDING -> STAND
  // transition (or SAFE) happened without a landing.
  RecordProperty("controller_jumps_landed", app.controller().status().jumps_landed);
}

}  // namespace
