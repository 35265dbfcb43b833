// The firmware's own stage table (firmware/app/stage_table.hpp) on the
// scheduler with a fake clock: budgets summed by hand from timing_params.hpp,
// and the overrun policy on the real rows: the estimate stage overrunning
// K = 3 ticks in a row calls the safe state exactly once, on the 3rd, naming
// estimate; the skippable log/monitor rows after it are skipped in those
// ticks; the required plan/control/safety/can_tx rows still run.
#include <gtest/gtest.h>

#include "tests/unit/scheduler/fake_clock.hpp"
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

// Runs `ticks` ticks on the fake clock, each starting at its ideal time, and
// checks that the safe state was called for the first time after tick
// `first_safe` (and only once). Returns the next ideal start.
int64_t runTicksExpectingSafeAfter(Scheduler& s, FakeClock& c, const SafeLog& log, int ticks, int first_safe) {
  int64_t ideal = 0;
  for (int t = 0; t < ticks; ++t) {
    c.set(ideal);
    ideal = s.runTick(ideal);
    EXPECT_EQ(log.calls, t < first_safe ? 0 : 1) << "after tick " << t;
  }
  return ideal;
}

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
    StageDef row = kStageTable[i];
    row.fn = &FakeStage::run;  // the real row with a fake cost
    ASSERT_TRUE(s.addStage(row, &st[i])) << row.name;
  }
  // estimate: 150 us (> its 100 us budget) on ticks 1, 2, 3; 1 us otherwise.
  st[kStageEstimate].costs = {1000, 150000, 150000, 150000, 1000, 1000};
  runTicksExpectingSafeAfter(s, c, log, 6, 3);
  EXPECT_EQ(log.stage, int(kStageEstimate));
  EXPECT_EQ(s.stageWork(kStageEstimate).overruns, 3u);
  // Required rows ran on all 6 ticks; log was skipped on the 3 overrun ticks.
  for (int i : {kStageCanRx, kStagePlan, kStageControl, kStageSafety, kStageCanTx}) EXPECT_EQ(st[i].runs, 6) << i;
  EXPECT_EQ(st[kStageLog].runs, 3);
  EXPECT_EQ(s.stageWork(kStageLog).skipped, 3u);
  // The monitor (phase 99) never came due in 6 ticks.
  EXPECT_EQ(st[kStageMonitor].runs, 0);
}

// A 4 ms wall tick (omnileap-fw --tick-us 4000): every budget 4x, by hand
// from timing_params.hpp, so the 1 kHz table's fit (700 of 1000 us) becomes
// 2800 of 4000 us; below the real period the real table is used.
TEST(FirmwareTable, WallTickScalesEveryBudgetByHand) {
  StageDef t[kNumStages];
  scaledStageTable(4000000, t);
  const int64_t want_us[kNumStages] = {400, 400, 400, 800, 200, 400, 120, 80};
  for (int i = 0; i < kNumStages; ++i) {
    EXPECT_STREQ(t[i].name, kStageTable[i].name);
    EXPECT_EQ(t[i].budget_ns, want_us[i] * 1000) << t[i].name;
    EXPECT_EQ(t[i].rate_div, kStageTable[i].rate_div);
    EXPECT_EQ(t[i].policy, kStageTable[i].policy);
    EXPECT_EQ(t[i].fn, kStageTable[i].fn);
  }
  EXPECT_EQ(worstTickBudget(t), 2800000);
  scaledStageTable(500000, t);  // faster than real: not allowed, the real table
  for (int i = 0; i < kNumStages; ++i) EXPECT_EQ(t[i].budget_ns, kStageTable[i].budget_ns);
  EXPECT_EQ(wallPeriodNs(500000), kT.period_ns);
}

// The overrun policy at a 4 ms wall tick: 150 us of estimate (over the real
// 100 us budget) is inside the scaled 400 us; 450 us three ticks in a row
// still forces the safe state once, on the 3rd.
TEST(FirmwareTable, ScaledTableKeepsTheOverrunPolicy) {
  FakeClock c;
  SafeLog log;
  SchedulerConfig cfg;
  cfg.period_ns = 4000000;
  cfg.max_consecutive_overruns = kT.max_consecutive_overruns;  // 3
  cfg.on_safe_state = &SafeLog::cb;
  cfg.safe_ctx = &log;
  Scheduler s(c, cfg);
  StageDef t[kNumStages];
  scaledStageTable(cfg.period_ns, t);
  FakeStage st[kNumStages];
  for (int i = 0; i < kNumStages; ++i) {
    st[i].clock = &c;
    st[i].costs = {1000};
    t[i].fn = &FakeStage::run;
    ASSERT_TRUE(s.addStage(t[i], &st[i])) << t[i].name;
  }
  st[kStageEstimate].costs = {150000, 150000, 150000, 450000, 450000, 450000};
  const int64_t ideal = runTicksExpectingSafeAfter(s, c, log, 6, 5);
  EXPECT_EQ(s.stageWork(kStageEstimate).overruns, 3u);
  EXPECT_EQ(ideal, 6 * 4000000);
  TickStats ts;
  s.readTick(ts);
  EXPECT_EQ(ts.missed, 0u);
}

}  // namespace
}  // namespace omnileap::fw
