// The two modes that let the firmware run against an emulator that cannot
// keep 1 kHz (omnileap-fw --tick-us, omnileap-robot-emu --lockstep), on the
// host, deterministically: FirmwareApp on in-process buses with a fake clock
// set to each tick's ideal start (every stage measures 0 ns, so no overrun
// policy interferes), through start-up, stand and one jump.
//  - A 4 ms wall tick is still 1 ms of robot time: the model trajectory is
//    bit-identical to the 1 ms run; the scheduler's next ideal start moves
//    4 ms per tick, it counts no missed tick, and every budget is 4x.
//  - With the real 1 ms period on the same 4 ms pace, the scheduler counts
//    3 missed slots per tick after the first (why --tick-us exists).
//  - The emulator in lockstep (receiveCommandSet + step) finds exactly one
//    complete command set after every firmware tick, from the first, and the
//    run is bit-identical to the in-process tick() after every firmware tick,
//    with no reply gap (FirmwareApp::replyGapTicks).
//  - --no-overrun-safe (AppConfig::overrun_safe = false): with a clock on
//    which every stage takes 150 us (over the 100 us budgets), the policy
//    forces SAFE on the 3rd tick when on, and is only counted when off;
//    every other safe-state cause stays (the supervisor is untouched).
//  - An emulator serving only after every 2nd firmware tick (replies a tick
//    late half the time): the gaps counted, tick by tick worked out below.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "drivers/can/inproc_bus.hpp"
#include "firmware/app/firmware_app.hpp"
#include "hil/emulator/actuator_emulator.hpp"
#include "tests/unit/scheduler/fake_clock.hpp"

using namespace omnileap;

namespace {

constexpr int kTicks = 4500;  // start-up ~2.3 s, 0.5 s dwell, one jump, landing

// Every read moves time on by step_ns: each stage measures exactly step_ns.
class SlowClock final : public platform::Clock {
 public:
  explicit SlowClock(int64_t step_ns) : step_(step_ns) {}
  int64_t now_ns() override { return now_ += step_; }

 private:
  int64_t now_ = 0;
  int64_t step_;
};

struct FwRun {
  can::InProcLink l0{"sim0"}, l1{"sim1"}, l2{"sim2"}, l3{"sim3"}, l4{"sim4"};
  can::CanBus* fw_side[fw::kIoBuses] = {&l0.a(), &l1.a(), &l2.a(), &l3.a(), &l4.a()};
  can::CanBus* model_side[hil::kEmuBuses] = {&l0.b(), &l1.b(), &l2.b(), &l3.b(), &l4.b()};
  hil::RobotSimulator sim;
  std::unique_ptr<hil::ActuatorEmulator> emu;
  fw::test::FakeClock clock;
  std::unique_ptr<fw::FirmwareApp> app;
  int64_t ideal = 0;
  std::vector<Vec12> q;  // model joint angles after every tick
  std::vector<double> z;  // model body height after every tick
  int incomplete_sets = 0;  // lockstep: firmware ticks after which the set was not complete

  explicit FwRun(int64_t wall_period_ns) {
    sim.resetStanding();
    emu = std::make_unique<hil::ActuatorEmulator>(sim, model_side);
    fw::AppConfig cfg;
    char err[128];
    EXPECT_TRUE(fw::parseJumpProgram("0:0.1", cfg.program, err, sizeof err)) << err;
    cfg.startup.hold_ticks = 5;  // the model starts standing (as omnileap-fw-sim --sim)
    cfg.wall_period_ns = wall_period_ns;
    app = std::make_unique<fw::FirmwareApp>(fw_side, clock, cfg);
  }
  void tick(bool lockstep) {
    clock.set(ideal);
    ideal = app->tick(ideal);
    if (lockstep) {
      if (emu->receiveCommandSet() && emu->commandsInSet() == kNumJoints)
        emu->step(1e-3);
      else
        ++incomplete_sets;
    } else {
      emu->tick(1e-3);
    }
    q.push_back(sim.truth().q);
    z.push_back(sim.truth().position.z());
  }
  void run(int n, bool lockstep) {
    for (int i = 0; i < n; ++i) tick(lockstep);
  }
};

// First tick at which two trajectories differ (-1: none).
int firstDifference(const FwRun& a, const FwRun& b) {
  if (a.q.size() != b.q.size()) return 0;
  for (size_t k = 0; k < a.q.size(); ++k)
    if (a.q[k] != b.q[k] || a.z[k] != b.z[k]) return int(k);
  return -1;
}

void expectOneJumpLandedNeverSafe(const FwRun& r) {
  EXPECT_EQ(r.app->mode(), fw::AppMode::kRun);
  EXPECT_FALSE(r.app->supervisor().safe());
  EXPECT_EQ(r.app->jumpsIssued(), 1);
  EXPECT_EQ(r.app->controller().status().jumps_started, 1);
  EXPECT_EQ(r.app->controller().status().jumps_landed, 1);
}

TEST(WallTick, FourMsWallTickIsStillOneMsOfRobotTime) {
  auto ref = std::make_unique<FwRun>(1000000);
  auto slow = std::make_unique<FwRun>(4000000);
  ref->run(kTicks, false);
  slow->run(kTicks, false);
  expectOneJumpLandedNeverSafe(*ref);
  expectOneJumpLandedNeverSafe(*slow);
  EXPECT_EQ(firstDifference(*ref, *slow), -1) << "the wall tick changed the robot's behaviour";

  const fw::Scheduler& s = slow->app->scheduler();
  EXPECT_EQ(s.periodNs(), 4000000);
  EXPECT_EQ(slow->ideal, int64_t(kTicks) * 4000000) << "next ideal start: 4 ms per tick";
  fw::TickStats ts;
  s.readTick(ts);
  EXPECT_EQ(ts.missed, 0u);
  EXPECT_EQ(ts.max_jitter_ns, 0);
  for (int i = 0; i < s.stageCount(); ++i)
    EXPECT_EQ(s.stage(i).budget_ns, 4 * fw::kStageTable[i].budget_ns) << s.stage(i).name;
  // The real-time run keeps the table's budgets.
  for (int i = 0; i < ref->app->scheduler().stageCount(); ++i)
    EXPECT_EQ(ref->app->scheduler().stage(i).budget_ns, fw::kStageTable[i].budget_ns);
}

TEST(WallTick, RealPeriodOnAFourMsPaceMissesThreeSlotsPerTick) {
  auto r = std::make_unique<FwRun>(1000000);
  const int n = 10;
  for (int k = 0; k < n; ++k) {
    // Tick k starts at 4 k ms; the scheduler expected it at its own ideal
    // (0, then 1 ms, then each time the late start + 1 ms: 5, 9, ... ms).
    r->clock.set(int64_t(k) * 4000000);
    r->ideal = r->app->tick(r->ideal);
    EXPECT_EQ(r->ideal, int64_t(k) * 4000000 + 1000000) << k;
    r->emu->tick(1e-3);
  }
  // Tick 0 on time (ideal 0); ticks 1..9 each 3 ms late: 3 whole slots missed each.
  fw::TickStats ts;
  r->app->scheduler().readTick(ts);
  EXPECT_EQ(ts.missed, uint64_t(3 * (n - 1)));
  EXPECT_EQ(ts.max_jitter_ns, 3000000);
}

TEST(Lockstep, EmulatorInLockstepGivesTheInProcessRun) {
  auto ref = std::make_unique<FwRun>(1000000);
  auto lock = std::make_unique<FwRun>(1000000);
  ref->run(kTicks, false);
  lock->run(kTicks, true);
  EXPECT_EQ(lock->incomplete_sets, 0) << "a firmware tick that did not send one command to every motor";
  EXPECT_EQ(lock->emu->ticks(), kTicks);
  expectOneJumpLandedNeverSafe(*lock);
  EXPECT_EQ(firstDifference(*ref, *lock), -1);
  EXPECT_EQ(lock->app->replyGapTicks(), 0);
  EXPECT_EQ(ref->app->replyGapTicks(), 0);
}

TEST(Lockstep, LateRepliesAreCountedAsReplyGaps) {
  auto r = std::make_unique<FwRun>(1000000);
  // The emulator serves after firmware ticks 1, 3, 5, ... (both queued sets).
  // Tick 0 and 1: no motor has answered yet (no gap). After tick 1 the
  // replies to sets 0 and 1 go out; tick 2 reads them; tick 3 reads nothing
  // (gap); tick 4 reads sets 2 and 3; ... gaps on ticks 3, 5, ..., 19.
  for (int k = 0; k < 20; ++k) {
    r->clock.set(r->ideal);
    r->ideal = r->app->tick(r->ideal);
    if (k % 2 == 1)
      while (r->emu->receiveCommandSet()) r->emu->step(1e-3);
  }
  EXPECT_EQ(r->emu->ticks(), 20);
  EXPECT_EQ(r->app->replyGapTicks(), 9);
  EXPECT_EQ(r->app->mode(), fw::AppMode::kStartup) << "one-tick gaps are within the start-up's timeouts";
}

TEST(OverrunPolicy, NoOverrunSafeCountsInsteadOfForcingSafe) {
  for (const bool policy : {true, false}) {
    can::InProcLink l0{"s0"}, l1{"s1"}, l2{"s2"}, l3{"s3"}, l4{"s4"};
    can::CanBus* fw_side[fw::kIoBuses] = {&l0.a(), &l1.a(), &l2.a(), &l3.a(), &l4.a()};
    can::CanBus* model_side[hil::kEmuBuses] = {&l0.b(), &l1.b(), &l2.b(), &l3.b(), &l4.b()};
    auto sim = std::make_unique<hil::RobotSimulator>();
    sim->resetStanding();
    hil::ActuatorEmulator emu(*sim, model_side);
    SlowClock clock(150000);  // 150 us per stage: over can_rx's 100 us budget on every tick
    fw::AppConfig cfg;
    cfg.startup.hold_ticks = 5;
    cfg.overrun_safe = policy;
    auto app = std::make_unique<fw::FirmwareApp>(fw_side, clock, cfg);
    int64_t ideal = 0;
    for (int k = 0; k < 10; ++k) {
      ideal = app->tick(ideal);
      emu.tick(1e-3);
      // Every required stage but control (200 us budget) overruns on ticks
      // 0, 1, 2: the policy fires on tick 2, once for each of those 5 stages.
      EXPECT_EQ(app->supervisor().safe(), policy && k >= 2) << "policy " << policy << " tick " << k;
    }
    EXPECT_EQ(app->overrunSafeEntries(), policy ? 5 : 0);
    EXPECT_EQ(app->overrunSafeSuppressed(), policy ? 0 : 5);
    EXPECT_EQ(app->scheduler().stageWork(fw::kStageControl).overruns, 0u);
    EXPECT_EQ(app->scheduler().stageWork(fw::kStageCanRx).overruns, 10u) << "overruns counted either way";
  }
}

}  // namespace
