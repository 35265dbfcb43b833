// RtBreather and breatheRunNs: the pause schedule that keeps a back-to-back
// SCHED_FIFO timing run under the kernel's RT bandwidth, driven by times
// written into the test (no clock), and the duty-cycle arithmetic worked by hand.
#include <gtest/gtest.h>

#include "platform/rt_throttle.hpp"

namespace omnileap::platform {
namespace {

TEST(RtBreather, PausesAfterRunThenRestartsAfterThePause) {
  RtBreather b(10000000, 1000000);  // 10 ms run, 1 ms pause
  b.start(5000);
  EXPECT_EQ(b.pauseUntil(5000), 0);
  EXPECT_EQ(b.pauseUntil(5000 + 9999999), 0);       // 1 ns short of 10 ms
  EXPECT_EQ(b.pauseUntil(5000 + 10000000), 5000 + 11000000);  // exactly 10 ms: pause 1 ms
  EXPECT_EQ(b.pauses(), 1);
  // The next run is counted from the end of the pause, not from when the
  // caller noticed: a caller waking 0.2 ms late does not shorten the run.
  EXPECT_EQ(b.pauseUntil(5000 + 11200000), 0);
  EXPECT_EQ(b.pauseUntil(5000 + 20999999), 0);
  EXPECT_EQ(b.pauseUntil(5000 + 21000000), 5000 + 22000000);
  EXPECT_EQ(b.pauses(), 2);
}

TEST(RtBreather, ZeroRunNeverPauses) {
  RtBreather b(0, 1000000);
  b.start(0);
  for (int64_t t = 0; t < 5000000000LL; t += 100000000) EXPECT_EQ(b.pauseUntil(t), 0);
  EXPECT_EQ(b.pauses(), 0);
}

TEST(RtBreather, DutyCycleOverASimulatedSecondStaysUnderTheLimit) {
  // Default bandwidth 950 ms per 1 s; half of it used -> run r with
  // r / (r + 1 ms) = 0.475  ->  r = 1 ms * 0.475 / 0.525 = 904761 ns.
  const RtBandwidth bw{true, false, 950000, 1000000};
  const int64_t run = breatheRunNs(bw, 1000000, 0.5);
  EXPECT_EQ(run, 904761);
  // Full use of the limit: 19 ms of run per 1 ms pause (95 %).
  EXPECT_NEAR(double(breatheRunNs(bw, 1000000, 1.0)), 19000000.0, 1.0);
  // Walk 2 s of 10 us ticks: the running time per 1 s window stays below 950 ms.
  RtBreather b(breatheRunNs(bw, 1000000, 0.9), 1000000);
  int64_t t = 0, busy = 0, busy_first_second = 0;
  b.start(0);
  while (t < 2000000000LL) {
    t += 10000;  // one tick
    busy += 10000;
    if (t <= 1000000000LL) busy_first_second = busy;
    const int64_t until = b.pauseUntil(t);
    if (until) t = until;
  }
  EXPECT_LT(busy_first_second, 950000000);
  EXPECT_GT(busy_first_second, 800000000);  // 0.9 * 95 % = 85.5 %, not a needlessly long pause
  EXPECT_GT(b.pauses(), 100);
}

TEST(RtBandwidthTest, UnlimitedOrWholePeriodNeedsNoPauseAndZeroRuntimeNoRun) {
  EXPECT_EQ(breatheRunNs(RtBandwidth{true, true, -1, 1000000}, 1000000, 0.5), 0);
  EXPECT_EQ(breatheRunNs(RtBandwidth{true, false, 1000000, 1000000}, 1000000, 0.5), 0);
  EXPECT_EQ(breatheRunNs(RtBandwidth{true, false, 0, 1000000}, 1000000, 0.5), -1);
  // Unknown (no /proc): assume the kernel default 950/1000.
  EXPECT_EQ(breatheRunNs(RtBandwidth{}, 1000000, 0.5), 904761);
}

TEST(RtBandwidthTest, ReadsThisKernelsLimitsWhenPresent) {
  const RtBandwidth b = rtBandwidth();
  if (!b.known) GTEST_SKIP() << "no /proc/sys/kernel/sched_rt_*_us here";
  EXPECT_GT(b.period_us, 0);
  EXPECT_TRUE(b.unlimited || b.runtime_us <= b.period_us);
}

}  // namespace
}  // namespace omnileap::platform
