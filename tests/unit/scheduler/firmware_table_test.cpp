// The firmware's own stage table (firmware/app/stage_table.hpp) on the
// scheduler with a fake clock: budgets summed by hand from timing_params.hpp,
// and the overrun policy on the real rows: the estimate stage overrunning
// K = 3 ticks in a row calls the safe state exactly once, on the 3rd, naming
// estimate; the optional log/monitor rows after it are skipped in those
// ticks; the required plan/control/safety/can_tx rows still run.
#include <gtest/gtest.h>

#include "fake_clock.hpp"
#include "firmware/app/stage_table.hpp"
#include "firmware/scheduler/scheduler.hpp"

namespace omnileap::fw {
namespace {

using test::FakeClock;
using test::FakeStage;

TEST(FirmwareTable, BudgetsAddUpByHand) {
  // can_rx 100 + estimate 100 + plan 100 + control 200 + safety 50 + can_tx 100
  // + log 30 = 680 us on every tick; + monitor 20 us on its tick (phase 99 of 100).
  EXPECT_EQ(budgetOfTick(kStageTable, 0), 680000);
  EXPECT_EQ(budgetOfTick(kStageTable, 99), 700000);
  EXPECT_EQ(budgetOfTick(kStageTable, 199), 700000);
  EXPECT_EQ(worstTickBudget(kStageTable), 700000);
  EXPECT_EQ(hyperperiod(kStageTable), 100u);
  EXPECT_LE(worstTickBudget(kStageTable), kT.period_ns - kT.margin_ns);
}

struct SafeLog {
  int calls = 0;
  int stage = -1;
  static void cb(void* p, int stage_index) {
    auto* l = static_cast<SafeLog*>(p);
    ++l->calls;
    l->stage = stage_index;
  }
};

TEST(FirmwareTable, EstimateOverrunningThreeTicksInARowForcesSafeOnce) {
  FakeClock c;
  SafeLog log;
  SchedulerConfig cfg;
  cfg.period_ns = kT.period_ns;
  cfg.max_consecutive_overruns = kT.max_consecutive_overruns;  // 3
  cfg.on_safe_state = &SafeLog::cb;
  cfg.safe_ctx = &log;
  Scheduler s(c, cfg);
  FakeStage st[kNumStages];
  for (int i = 0; i < kNumStages; ++i) {
    st[i].clock = &c;
    st[i].costs = {1000};  // 1 us: inside every budget
    ASSERT_TRUE(s.addStage(kStageTable[i], &FakeStage::run, &st[i])) << kStageTable[i].name;
  }
  // estimate: 150 us (> its 100 us budget) on ticks 1, 2, 3; 1 us otherwise.
  st[kStageEstimate].costs = {1000, 150000, 150000, 150000, 1000, 1000};
  int64_t ideal = 0;
  for (int t = 0; t < 6; ++t) {
    c.set(ideal);
    ideal = s.runTick(ideal);
    EXPECT_EQ(log.calls, t < 3 ? 0 : 1) << "after tick " << t;
  }
  EXPECT_EQ(log.stage, int(kStageEstimate));
  EXPECT_EQ(s.stageWork(kStageEstimate).overruns, 3u);
  // Required rows ran on all 6 ticks; log was skipped on the 3 overrun ticks.
  for (int i : {kStageCanRx, kStagePlan, kStageControl, kStageSafety, kStageCanTx}) EXPECT_EQ(st[i].runs, 6) << i;
  EXPECT_EQ(st[kStageLog].runs, 3);
  EXPECT_EQ(s.stageWork(kStageLog).skipped, 3u);
  // The monitor (phase 99) never came due in 6 ticks.
  EXPECT_EQ(st[kStageMonitor].runs, 0);
}

}  // namespace
}  // namespace omnileap::fw
