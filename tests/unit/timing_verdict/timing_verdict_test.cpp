// The attribution of overruns to the code or the machine, and the verdict
// with its exit status, on synthetic samples (no clock, no timing).
#include <gtest/gtest.h>

#include "hil/timing/timing_verdict.hpp"

using namespace omnileap::hil::timing;

namespace {

// A 100 us stage whose profiled worst case is 20000 instructions at 0.5 ns
// each: 10 us, well inside its budget.
StageCode fittingStage() {
  StageCode c;
  c.budget_ns = 100000;
  c.worst_instructions = 20000;
  c.ns_per_instruction = 0.5;
  return c;
}

const MachineThresholds kTh = thresholdsFromMedians(500, 60000);

}  // namespace

TEST(TimingVerdict, WorstNsIsInstructionsAtTheRate) {
  const StageCode c = fittingStage();
  EXPECT_EQ(c.worstNs(), 10000);
  EXPECT_TRUE(c.fits());
  StageCode u;
  u.budget_ns = 1000;
  EXPECT_FALSE(u.known());
  EXPECT_EQ(u.worstNs(), -1);
  EXPECT_FALSE(u.fits());
}

TEST(TimingVerdict, ThresholdsAreFourMediansAndAtLeastTenMicroseconds) {
  EXPECT_EQ(kTh.probe_ns, 10500);   // 500 + 10 us > 4 * 500
  EXPECT_EQ(kTh.wake_ns, 240000);   // 4 * 60 us > 60 us + 10 us
}

TEST(TimingVerdict, AStallSeenByTheProbeIsTheMachines) {
  OverrunSample s;
  s.run_ns = 2100000;  // a 2.1 ms hypervisor stall inside a 10 us stage
  s.probe_ns = 2000000;
  s.wake_ns = 50000;
  const Attribution a = attribute(fittingStage(), kTh, s);
  EXPECT_EQ(a.cause, Cause::kMachine);
  EXPECT_TRUE(a.probe_stalled);
  EXPECT_FALSE(a.wake_stalled);
  EXPECT_EQ(a.code_ns, 10000);
  EXPECT_STREQ(causeName(a.cause), "machine");
}

TEST(TimingVerdict, AWakeUpStallIsFlagged) {
  OverrunSample s;
  s.run_ns = 300000;
  s.probe_ns = 480;
  s.wake_ns = 900000;
  const Attribution a = attribute(fittingStage(), kTh, s);
  EXPECT_EQ(a.cause, Cause::kMachine);
  EXPECT_FALSE(a.probe_stalled);
  EXPECT_TRUE(a.wake_stalled);
}

TEST(TimingVerdict, LiveCountAboveTheProfileIsTheCodes) {
  OverrunSample s;
  s.run_ns = 120000;
  s.live_instructions = 30000;  // 15 us: inside the budget, but above the profiled 20000
  s.probe_ns = 3000000;         // even with the machine stalling in the same tick
  const Attribution a = attribute(fittingStage(), kTh, s);
  EXPECT_EQ(a.cause, Cause::kCode);
  EXPECT_TRUE(a.above_profile);
  EXPECT_TRUE(a.probe_stalled);
  EXPECT_EQ(a.code_ns, 15000);
}

TEST(TimingVerdict, LiveCountOverTheBudgetIsTheCodes) {
  StageCode c = fittingStage();
  c.worst_instructions = 400000;  // profile says 200 us: the profile itself does not fit
  OverrunSample s;
  s.run_ns = 260000;
  s.live_instructions = 250000;  // 125 us > 100 us
  const Attribution a = attribute(c, kTh, s);
  EXPECT_EQ(a.cause, Cause::kCode);
  EXPECT_FALSE(a.above_profile);
}

TEST(TimingVerdict, LiveCountInsideProfileAndBudgetIsTheMachines) {
  OverrunSample s;
  s.run_ns = 150000;
  s.live_instructions = 19000;  // 9.5 us of work in a 150 us run
  const Attribution a = attribute(fittingStage(), kTh, s);
  EXPECT_EQ(a.cause, Cause::kMachine);
  EXPECT_FALSE(a.probe_stalled);
  EXPECT_FALSE(a.wake_stalled);
}

TEST(TimingVerdict, WithoutPmuAProfileOverTheBudgetIsTheCodes) {
  StageCode c = fittingStage();
  c.worst_instructions = 300000;  // 150 us > 100 us
  OverrunSample s;
  s.run_ns = 140000;
  s.probe_ns = 500;
  s.wake_ns = 60000;
  const Attribution a = attribute(c, kTh, s);
  EXPECT_EQ(a.cause, Cause::kCode);
  EXPECT_EQ(a.code_ns, 150000);
  EXPECT_FALSE(a.probe_stalled);
}

TEST(TimingVerdict, VerdictAndExitCodes) {
  StageCode st[2] = {fittingStage(), fittingStage()};
  VerdictInput in;
  in.stages = st;
  in.n_stages = 2;
  in.tick_worst_ns = 40000;
  in.period_ns = 1000000;
  EXPECT_EQ(verdictOf(in), Verdict::kCodeFits);
  EXPECT_EQ(exitCodeOf(verdictOf(in)), 0);
  EXPECT_STREQ(verdictName(verdictOf(in)), "code_fits");

  in.machine_overruns = 3;
  EXPECT_EQ(verdictOf(in), Verdict::kMachineLimited);
  EXPECT_EQ(exitCodeOf(verdictOf(in)), kExitMachineLimited);
  EXPECT_EQ(kExitMachineLimited, 5);
  EXPECT_STREQ(verdictName(verdictOf(in)), "machine_limited");

  in.machine_overruns = 0;
  in.missed_ticks = 1;  // a late wake-up that cost a whole period
  EXPECT_EQ(verdictOf(in), Verdict::kMachineLimited);

  in.code_overruns = 1;  // one overrun of the code's outweighs the machine's
  EXPECT_EQ(verdictOf(in), Verdict::kCodeOver);
  EXPECT_EQ(exitCodeOf(verdictOf(in)), 1);
  EXPECT_STREQ(verdictName(verdictOf(in)), "code_over");
}

TEST(TimingVerdict, CodeThatDoesNotFitIsCodeOverEvenWithoutOverruns) {
  StageCode st[2] = {fittingStage(), fittingStage()};
  st[1].worst_instructions = 400000;  // 200 us > 100 us budget
  VerdictInput in;
  in.stages = st;
  in.n_stages = 2;
  in.tick_worst_ns = 210000;
  EXPECT_EQ(verdictOf(in), Verdict::kCodeOver);
  st[1] = fittingStage();
  EXPECT_EQ(verdictOf(in), Verdict::kCodeFits);
  in.tick_worst_ns = 1000001;  // the worst tick longer than the period
  EXPECT_EQ(verdictOf(in), Verdict::kCodeOver);
  in.tick_worst_ns = -1;  // not profiled: no claim that the code fits
  EXPECT_EQ(verdictOf(in), Verdict::kCodeOver);
  st[0].worst_instructions = -1;
  in.tick_worst_ns = 40000;
  EXPECT_EQ(verdictOf(in), Verdict::kCodeOver);
}
