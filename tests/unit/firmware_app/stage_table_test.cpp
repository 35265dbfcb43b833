// One row per stage: a table whose rows are reordered, or whose functions
// are swapped between two rows, or that binds one function twice, fails the
// check stage_table.hpp static_asserts on kStageTable, so such a table cannot
// compile as the firmware's. The real table passes and each of its rows
// carries its own stage's name, function and budget into the scheduler.
#include <gtest/gtest.h>

#include "firmware/app/stage_table.hpp"
#include "firmware/scheduler/scheduler.hpp"
#include "tests/unit/scheduler/fake_clock.hpp"

namespace omnileap::fw {
namespace {

template <int N>
struct Table {
  StageDef row[N];
};
constexpr Table<kNumStages> copyOf(const StageDef (&t)[kNumStages]) {
  Table<kNumStages> c{};
  for (int i = 0; i < kNumStages; ++i) c.row[i] = t[i];
  return c;
}
constexpr Table<kNumStages> swappedRows(int a, int b) {
  Table<kNumStages> c = copyOf(kStageTable);
  const StageDef t = c.row[a];
  c.row[a] = c.row[b];
  c.row[b] = t;
  return c;
}
constexpr Table<kNumStages> swappedFunctions(int a, int b) {
  Table<kNumStages> c = copyOf(kStageTable);
  const StageFn f = c.row[a].fn;
  c.row[a].fn = c.row[b].fn;
  c.row[b].fn = f;
  return c;
}
constexpr Table<kNumStages> functionTwice(int from, int to) {
  Table<kNumStages> c = copyOf(kStageTable);
  c.row[to].fn = c.row[from].fn;
  return c;
}

constexpr Table<kNumStages> kReal = copyOf(kStageTable);
static_assert(rowsMatchIds(kReal.row, kStageKeys), "the real table passes");
// Two rows moved (names, functions and budgets travel together, but the
// StageId of each now points at the other's row).
constexpr Table<kNumStages> kPlanControl = swappedRows(kStagePlan, kStageControl);
static_assert(!rowsMatchIds(kPlanControl.row, kStageKeys), "reordered rows are refused");
constexpr Table<kNumStages> kLogMonitor = swappedRows(kStageLog, kStageMonitor);
static_assert(!rowsMatchIds(kLogMonitor.row, kStageKeys), "reordered rows are refused");
// The functions exchanged between two rows that keep their names/budgets.
constexpr Table<kNumStages> kFnSwap = swappedFunctions(kStageEstimate, kStageSafety);
static_assert(!rowsMatchIds(kFnSwap.row, kStageKeys), "a function under another stage's name is refused");
// One function bound twice (the other stage's own function gone).
constexpr Table<kNumStages> kTwice = functionTwice(kStageCanTx, kStageLog);
static_assert(!rowsMatchIds(kTwice.row, kStageKeys), "a function in two rows is refused");

TEST(StageTable, ReorderedOrSwappedTablesAreRefused) {
  EXPECT_TRUE(rowsMatchIds(kReal.row, kStageKeys));
  // Every pair of rows swapped, and every pair of functions swapped: refused.
  for (int a = 0; a < kNumStages; ++a)
    for (int b = a + 1; b < kNumStages; ++b) {
      EXPECT_FALSE(rowsMatchIds(swappedRows(a, b).row, kStageKeys)) << a << " " << b;
      EXPECT_FALSE(rowsMatchIds(swappedFunctions(a, b).row, kStageKeys)) << a << " " << b;
      EXPECT_FALSE(rowsMatchIds(functionTwice(a, b).row, kStageKeys)) << a << " " << b;
    }
}

TEST(StageTable, EachRowReachesTheSchedulerWithItsOwnNameFunctionAndBudget) {
  const int64_t budget[kNumStages] = {kT.can_rx_budget_ns, kT.estimate_budget_ns, kT.plan_budget_ns,
                                      kT.control_budget_ns, kT.safety_budget_ns,  kT.can_tx_budget_ns,
                                      kT.log_budget_ns,     kT.monitor_budget_ns};
  const StageFn fn[kNumStages] = {&AppStages::canRx,  &AppStages::estimate, &AppStages::plan, &AppStages::control,
                                  &AppStages::safety, &AppStages::canTx,    &AppStages::log,  &AppStages::monitor};
  test::FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  ASSERT_TRUE(s.addStages(kStageTable, nullptr));
  ASSERT_EQ(s.stageCount(), kNumStages);
  for (int i = 0; i < kNumStages; ++i) {
    EXPECT_STREQ(s.stage(i).name, kStageKeys[i].name);
    EXPECT_EQ(s.stage(i).fn, fn[i]) << s.stage(i).name;
    EXPECT_EQ(s.stage(i).budget_ns, budget[i]) << s.stage(i).name;
    EXPECT_EQ(s.findStage(kStageKeys[i].name), i);
  }
}

}  // namespace
}  // namespace omnileap::fw
