// The first cause is what the firmware reports: a vanished SLCAN adapter
// (hang-up of its pty) is named "adapter lost" with the device's own text,
// not bus-off or a reply timeout; the motor timeouts it causes later are
// added to the causes but do not replace it; an overrunning can_rx (what a
// garbage-streaming adapter causes) is named as a stage overrun with the
// stage, not "controller SAFE"; a start-up that fails because an adapter is
// gone says so first.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "drivers/can/inproc_bus.hpp"
#include "drivers/slcan/slcan_bus.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/io/robot_io.hpp"
#include "firmware/runtime/describe.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "hil/emulator/inproc_robot.hpp"
#include "hil/emulator/slcan_adapter_emulator.hpp"
#include "platform/clock.hpp"

using namespace omnileap;

namespace {

bool has(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

can::Status openWith(can::SlcanBus& bus, hil::SlcanAdapterEmulator& emu) {
  std::atomic<bool> stop{false};
  std::thread t([&] {
    while (!stop.load()) {
      emu.pump();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const can::Status s = bus.open();
  stop = true;
  t.join();
  return s;
}

// Every clock read moves time on by step_ns: every stage measures step_ns.
class SteppingClock final : public platform::Clock {
 public:
  explicit SteppingClock(int64_t step_ns) : step_(step_ns) {}
  int64_t now_ns() override { return now_ += step_; }

 private:
  int64_t now_ = 0;
  int64_t step_;
};

}  // namespace

// RobotIo over a real SlcanBus on an emulated adapter; the adapter hangs up.
TEST(FirstCause, SlcanHangUpIsAdapterLostWithTheDevicesText) {
  hil::SlcanAdapterEmulator adapter;
  ASSERT_TRUE(adapter.start()) << adapter.error();
  can::SlcanBus bus(adapter.slavePath());
  ASSERT_EQ(openWith(bus, adapter), can::Status::kOk) << bus.lastError();
  can::CanBus* buses[fw::kIoBuses] = {&bus, nullptr, nullptr, nullptr, nullptr};
  fw::RobotIo io(buses);
  fw::SafetySupervisor sup;
  sup.arm(0);
  io.receive(0, 0.0);
  EXPECT_EQ(sup.update(io.health(), false), uint32_t(fw::kFaultNone));
  adapter.hangUp();
  // The vanished device is seen on the next reads (the pty reports EIO / EOF).
  int64_t t = 1;
  for (; t < 200 && !io.busLost(0); ++t) {
    bus.poll(0, 1000000);
    io.receive(t, double(t) * 1e-3);
  }
  ASSERT_TRUE(io.busLost(0)) << bus.lastError();
  EXPECT_FALSE(io.busOff(0));
  sup.update(io.health(), false);
  ASSERT_TRUE(sup.safe());
  EXPECT_EQ(sup.firstCause() & fw::kFaultAdapterLost, uint32_t(fw::kFaultAdapterLost));
  EXPECT_STREQ(fw::faultName(sup.firstCause()), "adapter lost");
  EXPECT_EQ(sup.faultBus(), 0);
  EXPECT_TRUE(has(io.busError(0), "vanished")) << io.busError(0);
  // Later the motors time out too: added to the causes, the first stays.
  for (int k = 0; k < 20; ++k, ++t) {
    io.receive(t, double(t) * 1e-3);
    sup.update(io.health(), false);
  }
  EXPECT_TRUE(sup.safeCauses() & fw::kFaultMotorTimeout);
  EXPECT_STREQ(fw::faultName(sup.firstCause()), "adapter lost");
}

// The whole firmware on the in-process robot: a bus whose device goes away
// in the run is reported as adapter lost, at its tick, with the bus's text.
TEST(FirstCause, FirmwareReportsAdapterLostNotTheTimeoutsItCaused) {
  static hil::InProcRobot robot;
  static platform::MonotonicClock clock;
  fw::AppConfig cfg;
  cfg.startup.hold_ticks = 5;
  static fw::FirmwareApp app(robot.fw_side, clock, cfg);
  int64_t ideal = platform::monotonicNs();
  int k = 0;
  for (; k < 5000 && app.mode() != fw::AppMode::kRun; ++k) {
    ideal = app.tick(ideal);
    robot.emu.tick(1e-3);
  }
  ASSERT_EQ(app.mode(), fw::AppMode::kRun);
  for (int i = 0; i < 20; ++i) {
    ideal = app.tick(ideal);
    robot.emu.tick(1e-3);
  }
  ASSERT_FALSE(app.supervisor().safe());
  robot.link[1].a().setDown(true);  // the firmware's end of bus 1 is gone
  const int64_t lost_at = app.tickIndex() + 1;
  for (int i = 0; i < 30; ++i) {
    ideal = app.tick(ideal);
    robot.emu.tick(1e-3);
  }
  ASSERT_TRUE(app.supervisor().safe());
  EXPECT_EQ(app.supervisor().safeSinceTick(), lost_at);
  EXPECT_TRUE(app.supervisor().safeCauses() & fw::kFaultMotorTimeout);  // its motors fell silent
  char why[fwrt::kDescribeCap];
  const std::string d = fwrt::describeSafe(app, why, sizeof why);
  EXPECT_EQ(d.rfind("adapter lost (bus 1: sim1", 0), 0u) << d;
  EXPECT_TRUE(has(d, ("at tick " + std::to_string(lost_at)).c_str())) << d;
  EXPECT_FALSE(has(d, "timeout")) << d;
}

// Every stage measures 1 ms (over every budget): can_rx overruns on ticks 0,
// 1, 2, and the policy forces SAFE at tick 2, named with the stage.
TEST(FirstCause, OverrunIsNamedWithItsStageNotAsControllerSafe) {
  static hil::InProcRobot robot;
  static SteppingClock clock(1000000);
  fw::AppConfig cfg;
  static fw::FirmwareApp app(robot.fw_side, clock, cfg);
  int64_t ideal = 0;
  for (int i = 0; i < 3; ++i) {
    ideal = app.tick(ideal);
    robot.emu.tick(1e-3);
  }
  ASSERT_TRUE(app.supervisor().safe());
  EXPECT_EQ(app.supervisor().firstCause(), uint32_t(fw::kFaultOverrun));
  EXPECT_EQ(app.supervisor().safeSinceTick(), 2);
  char why[fwrt::kDescribeCap];
  const std::string d = fwrt::describeSafe(app, why, sizeof why);
  EXPECT_EQ(d, "stage overrun (can_rx over its budget 3 ticks in a row) at tick 2");
}

// A bus gone before the start: the start-up's failure names it first.
TEST(FirstCause, StartupFailureNamesTheLostAdapterFirst) {
  static hil::InProcRobot robot;
  static platform::MonotonicClock clock;
  robot.link[2].a().setDown(true);
  fw::AppConfig cfg;
  cfg.startup.hold_ticks = 5;
  static fw::FirmwareApp app(robot.fw_side, clock, cfg);
  int64_t ideal = platform::monotonicNs();
  for (int k = 0; k < 3000 && app.mode() == fw::AppMode::kStartup; ++k) {
    ideal = app.tick(ideal);
    robot.emu.tick(1e-3);
  }
  ASSERT_EQ(app.mode(), fw::AppMode::kFailed);
  char why[fwrt::kDescribeCap];
  const std::string d = fwrt::startupFailure(app, why, sizeof why);
  EXPECT_EQ(d.rfind("adapter lost (bus 2: sim2", 0), 0u) << d;
  EXPECT_GE(app.failedTick(), 0);
  EXPECT_TRUE(has(d, ("start-up failed at tick " + std::to_string(app.failedTick())).c_str())) << d;
}
