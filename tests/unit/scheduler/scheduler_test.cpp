// Deterministic scheduler tests on a fake clock: every measured duration is
// the scripted cost of a fake stage, so counters are checked exactly.
#include <gtest/gtest.h>

#include "fake_clock.hpp"
#include "firmware/scheduler/scheduler.hpp"

namespace omnileap::fw {
namespace {

using test::FakeClock;
using test::FakeStage;

constexpr int64_t kPeriod = 1000000;

struct SafeLog {
  int calls = 0;
  int stage = -1;
  uint64_t tick = 0;
  const Scheduler* sched = nullptr;
  static void cb(void* p, int stage_index) {
    auto* l = static_cast<SafeLog*>(p);
    ++l->calls;
    l->stage = stage_index;
    l->tick = l->sched ? l->sched->tickIndex() : 0;
  }
};

constexpr OverrunPolicy kReq = OverrunPolicy::kRequired;
constexpr OverrunPolicy kSkip = OverrunPolicy::kSkippable;
StageDef def(const char* name, uint32_t div, uint32_t phase, int64_t budget, OverrunPolicy policy, StageFn fn) {
  return StageDef{name, fn, div, phase, budget, policy};
}
void noop(void*) {}

// Runs n ticks, each starting exactly on its ideal time.
void runTicks(Scheduler& s, FakeClock& c, int n) {
  for (int i = 0; i < n; ++i) {
    const int64_t ideal = int64_t(s.tickIndex()) * kPeriod;
    c.set(ideal);
    s.runTick(ideal);
  }
}

TEST(Histogram, BucketEdges) {
  EXPECT_EQ(histBucket(0), 0);
  EXPECT_EQ(histBucket(999), 0);
  EXPECT_EQ(histBucket(1000), 1);
  EXPECT_EQ(histBucket(1999), 1);
  EXPECT_EQ(histBucket(2000), 2);
  EXPECT_EQ(histBucket(3999), 2);
  EXPECT_EQ(histBucket(4000), 3);
  EXPECT_EQ(histBucket(16383999), 14);  // [8.192 ms, 16.384 ms)
  EXPECT_EQ(histBucket(16384000), 15);
  EXPECT_EQ(histBucket(int64_t(1) << 40), 15);
  for (int b = 1; b < kHistBuckets; ++b) {
    EXPECT_EQ(histBucket(histBucketLow(b)), b);
    EXPECT_EQ(histBucket(histBucketLow(b) - 1), b - 1);
  }
}

// The table arithmetic the firmware's compile-time checks rest on, at run
// time on hand-worked tables (a wrong answer fails here as a test, and the
// same calls in stage_table.hpp's static_asserts fail the build).
TEST(StageTable, HyperperiodBudgetAndRateArithmetic) {
  // 1 kHz stage 100 us, 500 Hz phase 0 200 us, 500 Hz phase 1 300 us, 10 Hz 50 us.
  constexpr StageDef t[] = {{"a", &noop, 1, 0, 100, kReq}, {"b", &noop, 2, 0, 200, kReq}, {"c", &noop, 2, 1, 300, kReq},
                            {"d", &noop, 100, 0, 50, kSkip}};
  EXPECT_TRUE(ratesValid(t, 1000)) << "valid table";
  EXPECT_TRUE(hyperperiod(t) == 100) << "lcm(1,2,2,100)";
  EXPECT_TRUE(budgetOfTick(t, 0) == 100 + 200 + 50) << "tick 0: a, b, d";
  EXPECT_TRUE(budgetOfTick(t, 1) == 100 + 300) << "tick 1: a, c";
  EXPECT_TRUE(worstTickBudget(t) == 400) << "worst is an odd tick";
  constexpr StageDef bad_phase[] = {{"x", &noop, 2, 2, 10, kReq}};
  EXPECT_TRUE(!ratesValid(bad_phase, 1000)) << "phase must be < rate_div";
  constexpr StageDef bad_div[] = {{"x", &noop, 3, 0, 10, kReq}};
  EXPECT_TRUE(!ratesValid(bad_div, 1000)) << "3 does not divide 1000";
  constexpr StageDef lcm[] = {{"x", &noop, 4, 0, 10, kReq}, {"y", &noop, 10, 0, 10, kReq}};
  EXPECT_TRUE(hyperperiod(lcm) == 20) << "lcm(4,10)";
  constexpr StageDef no_fn[] = {{"x", nullptr, 1, 0, 10, kReq}};
  EXPECT_TRUE(!ratesValid(no_fn, 1000)) << "every row needs a function";
}

TEST(Scheduler, RejectsBadStages) {
  FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  FakeStage f;
  f.clock = &c;
  EXPECT_FALSE(s.addStage(def("x", 0, 0, 10, kReq, &FakeStage::run), &f));
  EXPECT_FALSE(s.addStage(def("x", 2, 2, 10, kReq, &FakeStage::run), &f));
  EXPECT_FALSE(s.addStage(def("x", 1, 0, 0, kReq, &FakeStage::run), &f));
  EXPECT_FALSE(s.addStage(def("x", 1, 0, 10, kReq, nullptr), &f));
  for (int i = 0; i < kMaxStages; ++i) EXPECT_TRUE(s.addStage(def("x", 1, 0, 10, kReq, &FakeStage::run), &f));
  EXPECT_FALSE(s.addStage(def("x", 1, 0, 10, kReq, &FakeStage::run), &f));
}

TEST(Scheduler, RatesRunOnTheirTicks) {
  FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  FakeStage every, even, odd, tenth;
  for (FakeStage* f : {&every, &even, &odd, &tenth}) {
    f->clock = &c;
    f->costs = {1000};
  }
  uint64_t tick = 0;
  for (FakeStage* f : {&every, &even, &odd, &tenth}) f->tick_of = &tick;
  ASSERT_TRUE(s.addStage(def("every", 1, 0, 5000, kReq, &FakeStage::run), &every));
  ASSERT_TRUE(s.addStage(def("wbc500", 2, 0, 5000, kReq, &FakeStage::run), &even));
  ASSERT_TRUE(s.addStage(def("odd500", 2, 1, 5000, kReq, &FakeStage::run), &odd));
  ASSERT_TRUE(s.addStage(def("ten", 10, 3, 5000, kSkip, &FakeStage::run), &tenth));
  for (int i = 0; i < 20; ++i) {
    tick = s.tickIndex();
    const int64_t ideal = int64_t(tick) * kPeriod;
    c.set(ideal);
    s.runTick(ideal);
    EXPECT_TRUE(s.ranLastTick(0));
    EXPECT_EQ(s.ranLastTick(1), i % 2 == 0) << i;
    EXPECT_EQ(s.ranLastTick(2), i % 2 == 1) << i;
    EXPECT_EQ(s.ranLastTick(3), i % 10 == 3) << i;
  }
  EXPECT_EQ(every.runs, 20);
  EXPECT_EQ(even.runs, 10);
  EXPECT_EQ(odd.runs, 10);
  EXPECT_EQ(tenth.runs, 2);
  EXPECT_EQ(even.ran_on_ticks, (std::vector<uint64_t>{0, 2, 4, 6, 8, 10, 12, 14, 16, 18}));
  EXPECT_EQ(tenth.ran_on_ticks, (std::vector<uint64_t>{3, 13}));
  EXPECT_EQ(s.stageWork(1).count, 10u);
}

TEST(Scheduler, CountersExactForScriptedCosts) {
  FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  FakeStage a, b;
  a.clock = b.clock = &c;
  a.costs = {500, 1500, 3000, 1500};
  b.costs = {7000};
  ASSERT_TRUE(s.addStage(def("a", 1, 0, 100000, kReq, &FakeStage::run), &a));
  ASSERT_TRUE(s.addStage(def("b", 1, 0, 100000, kReq, &FakeStage::run), &b));
  runTicks(s, c, 4);
  StageStats st;
  s.readStage(0, st);
  EXPECT_EQ(st.count, 4u);
  EXPECT_EQ(st.min_ns, 500);
  EXPECT_EQ(st.max_ns, 3000);
  EXPECT_EQ(st.last_ns, 1500);
  EXPECT_EQ(st.sum_ns, 6500);
  EXPECT_DOUBLE_EQ(st.mean_ns(), 1625.0);
  uint64_t want[kHistBuckets] = {1, 2, 1};  // 500 | 1500 1500 | 3000
  for (int i = 0; i < kHistBuckets; ++i) EXPECT_EQ(st.hist[i], want[i]) << i;
  EXPECT_EQ(st.overruns, 0u);
  // b is timed from a's end, not from the tick start: exactly 7000 each.
  s.readStage(1, st);
  EXPECT_EQ(st.min_ns, 7000);
  EXPECT_EQ(st.max_ns, 7000);
  EXPECT_EQ(st.hist[3], 4u);  // [4 us, 8 us)
  TickStats k;
  s.readTick(k);
  EXPECT_EQ(k.ticks, 4u);
  EXPECT_EQ(k.last_ns, 1500 + 7000);
  EXPECT_EQ(k.max_ns, 3000 + 7000);
  EXPECT_EQ(k.max_jitter_ns, 0);
  EXPECT_EQ(k.missed, 0u);
}

TEST(Scheduler, OverrunIsStrictlyLongerThanBudget) {
  FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  FakeStage a;
  a.clock = &c;
  a.costs = {1000, 1001, 999, 5000, 1000};
  ASSERT_TRUE(s.addStage(def("a", 1, 0, 1000, kSkip, &FakeStage::run), &a));
  runTicks(s, c, 5);
  EXPECT_EQ(s.stageWork(0).overruns, 2u);  // 1001 and 5000
  EXPECT_EQ(s.stageWork(0).consecutive_overruns, 0u);
}

TEST(Scheduler, OverrunSkipsLaterOptionalStagesOfThatTickOnly) {
  FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  FakeStage opt_before, req, opt_after, req_after, opt_last;
  for (FakeStage* f : {&opt_before, &req, &opt_after, &req_after, &opt_last}) {
    f->clock = &c;
    f->costs = {100};
  }
  req.costs = {2000, 100};  // overruns on its first run only
  ASSERT_TRUE(s.addStage(def("opt_before", 1, 0, 1000, kSkip, &FakeStage::run), &opt_before));
  ASSERT_TRUE(s.addStage(def("req", 1, 0, 1000, kReq, &FakeStage::run), &req));
  ASSERT_TRUE(s.addStage(def("opt_after", 1, 0, 1000, kSkip, &FakeStage::run), &opt_after));
  ASSERT_TRUE(s.addStage(def("req_after", 1, 0, 1000, kReq, &FakeStage::run), &req_after));
  ASSERT_TRUE(s.addStage(def("opt_last", 1, 0, 1000, kSkip, &FakeStage::run), &opt_last));
  runTicks(s, c, 1);
  EXPECT_EQ(opt_before.runs, 1);
  EXPECT_EQ(req.runs, 1);
  EXPECT_EQ(opt_after.runs, 0);
  EXPECT_EQ(req_after.runs, 1);  // required stages always run
  EXPECT_EQ(opt_last.runs, 0);
  EXPECT_EQ(s.stageWork(2).skipped, 1u);
  EXPECT_EQ(s.stageWork(4).skipped, 1u);
  EXPECT_EQ(s.stageWork(1).overruns, 1u);
  EXPECT_FALSE(s.ranLastTick(2));
  runTicks(s, c, 1);  // next tick: nothing overruns, all run
  EXPECT_EQ(opt_after.runs, 1);
  EXPECT_EQ(opt_last.runs, 1);
  EXPECT_EQ(s.stageWork(2).skipped, 1u);
}

TEST(Scheduler, OptionalOverrunAlsoSkipsLaterOptionals) {
  FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  FakeStage o1, o2;
  o1.clock = o2.clock = &c;
  o1.costs = {5000};
  ASSERT_TRUE(s.addStage(def("o1", 1, 0, 1000, kSkip, &FakeStage::run), &o1));
  ASSERT_TRUE(s.addStage(def("o2", 1, 0, 1000, kSkip, &FakeStage::run), &o2));
  runTicks(s, c, 3);
  EXPECT_EQ(o1.runs, 3);
  EXPECT_EQ(o2.runs, 0);
  EXPECT_EQ(s.stageWork(1).skipped, 3u);
}

TEST(Scheduler, SafeStateExactlyOnKthConsecutiveRequiredOverrun) {
  FakeClock c;
  SafeLog log;
  SchedulerConfig cfg;
  cfg.max_consecutive_overruns = 3;
  cfg.on_safe_state = &SafeLog::cb;
  cfg.safe_ctx = &log;
  Scheduler s(c, cfg);
  log.sched = &s;
  FakeStage pre, req, opt;
  pre.clock = req.clock = opt.clock = &c;
  // tick:      0     1     2    3     4     5     6     7     8    9     10    11
  req.costs = {2000, 2000, 500, 2000, 2000, 2000, 2000, 2000, 500, 2000, 2000, 2000};
  opt.costs = {5000};  // an optional stage overrunning every tick never triggers the safe state
  ASSERT_TRUE(s.addStage(def("pre", 1, 0, 1000, kReq, &FakeStage::run), &pre));
  ASSERT_TRUE(s.addStage(def("req", 1, 0, 1000, kReq, &FakeStage::run), &req));
  ASSERT_TRUE(s.addStage(def("opt", 1, 0, 1000, kSkip, &FakeStage::run), &opt));
  for (int t = 0; t < 12; ++t) {
    runTicks(s, c, 1);
    const int want = t < 5 ? 0 : t < 11 ? 1 : 2;
    EXPECT_EQ(log.calls, want) << "after tick " << t;
    if (t == 5) {
      EXPECT_EQ(log.stage, 1);
      EXPECT_EQ(log.tick, 5u);  // called inside tick 5, before the tick index advances
    }
  }
  EXPECT_EQ(s.stageWork(1).overruns, 10u);
  EXPECT_EQ(s.tickWork().safe_state_entries, 2u);
}

TEST(Scheduler, JitterAndMissedTicks) {
  FakeClock c;
  Scheduler s(c, SchedulerConfig{});
  FakeStage a;
  a.clock = &c;
  a.costs = {10000};
  ASSERT_TRUE(s.addStage(def("a", 1, 0, 100000, kReq, &FakeStage::run), &a));
  int64_t ideal = 0;
  // Tick 0 on time.
  c.set(0);
  ideal = s.runTick(ideal);
  EXPECT_EQ(ideal, kPeriod);
  // Tick 1 starts 300 us late: jitter only.
  c.set(kPeriod + 300000);
  ideal = s.runTick(ideal);
  EXPECT_EQ(ideal, 2 * kPeriod);
  TickStats k;
  s.readTick(k);
  EXPECT_EQ(k.last_jitter_ns, 300000);
  EXPECT_EQ(k.missed, 0u);
  // Tick 2 starts 2.5 periods late: slots 2 and 3 are missed, the next ideal is slot 5.
  c.set(2 * kPeriod + 2500000);
  ideal = s.runTick(ideal);
  EXPECT_EQ(ideal, 5 * kPeriod);
  s.readTick(k);
  EXPECT_EQ(k.missed, 2u);
  EXPECT_EQ(k.last_jitter_ns, 2500000);
  EXPECT_EQ(k.max_jitter_ns, 2500000);
  EXPECT_EQ(k.min_jitter_ns, 0);
  // Tick 3 exactly one period late: one slot missed.
  c.set(5 * kPeriod + kPeriod);
  ideal = s.runTick(ideal);
  EXPECT_EQ(ideal, 7 * kPeriod);
  s.readTick(k);
  EXPECT_EQ(k.missed, 3u);
  EXPECT_EQ(k.ticks, 4u);
  // jitter histogram: 0 -> bucket 0; 300 us -> [256, 512) us = bucket 9; 2.5 ms -> bucket 12; 1 ms -> bucket 10
  EXPECT_EQ(k.jitter_hist[0], 1u);
  EXPECT_EQ(k.jitter_hist[9], 1u);
  EXPECT_EQ(k.jitter_hist[12], 1u);
  EXPECT_EQ(k.jitter_hist[10], 1u);
}

TEST(Scheduler, ClearConsecutiveRestartsK) {
  FakeClock c;
  SafeLog log;
  SchedulerConfig cfg;
  cfg.max_consecutive_overruns = 2;
  cfg.on_safe_state = &SafeLog::cb;
  cfg.safe_ctx = &log;
  Scheduler s(c, cfg);
  FakeStage r;
  r.clock = &c;
  r.costs = {2000};
  ASSERT_TRUE(s.addStage(def("r", 1, 0, 1000, kReq, &FakeStage::run), &r));
  runTicks(s, c, 1);
  s.clearConsecutive();
  runTicks(s, c, 1);
  EXPECT_EQ(log.calls, 0);
  runTicks(s, c, 1);
  EXPECT_EQ(log.calls, 1);
}

}  // namespace
}  // namespace omnileap::fw
