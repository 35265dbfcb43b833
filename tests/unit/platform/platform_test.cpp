// Platform layer: clock and sleep ordering, TSC calibration against the
// clock, and every RT set-up call returning ok or a one-line warning (never
// aborting) whatever the privileges of the user running the tests.
#include <gtest/gtest.h>

#include <cstring>
#include <sys/mman.h>

#include <thread>

#include "platform/clock.hpp"
#include "platform/realtime.hpp"
#include "platform/tsc.hpp"

namespace omnileap::platform {
namespace {

void expectOkOrWarning(const RtResult& r, const char* what) {
  if (r.ok) {
    EXPECT_STREQ(r.message, "") << what;
  } else {
    EXPECT_GT(std::strlen(r.message), 10u) << what;
    EXPECT_EQ(std::strchr(r.message, '\n'), nullptr) << what << ": one line";
    EXPECT_EQ(std::strncmp(r.message, "warning: ", 9), 0) << r.message;
    std::printf("  [%s] %s\n", what, r.message);
  }
}

TEST(Clock, MonotonicNeverGoesBack) {
  MonotonicClock c;
  int64_t prev = c.now_ns();
  for (int i = 0; i < 200000; ++i) {
    const int64_t t = c.now_ns();
    ASSERT_GE(t, prev);
    prev = t;
  }
}

TEST(Sleep, WakesAtOrAfterTheDeadline) {
  for (int64_t d : {0LL, 1000LL, 100000LL, 2000000LL}) {
    const int64_t deadline = monotonicNs() + d;
    sleepUntil(deadline);
    EXPECT_GE(monotonicNs(), deadline) << d;
  }
  // A deadline in the past returns (no hang).
  sleepUntil(monotonicNs() - 1000000000LL);
}

TEST(Tsc, CalibrationAgreesWithClockWithinOnePercent) {
  const TscCalibration cal = calibrateTsc(20000000);
  if (!cal.ok) GTEST_SKIP() << "TSC not advancing on this CPU";
  EXPECT_GT(cal.ns_per_tick, 0.0);
  TscClock tc(cal);
  // Over a 50 ms interval measured by both clocks, the elapsed times agree to 1 %.
  const int64_t c0 = monotonicNs();
  const int64_t t0 = tc.now_ns();
  sleepUntil(c0 + 50000000);
  const int64_t c1 = monotonicNs();
  const int64_t t1 = tc.now_ns();
  const double dc = double(c1 - c0), dt = double(t1 - t0);
  EXPECT_NEAR(dt / dc, 1.0, 0.01) << "clock " << dc << " ns, tsc " << dt << " ns";
  // And the TSC clock is monotonic on this thread.
  int64_t prev = tc.now_ns();
  for (int i = 0; i < 100000; ++i) {
    const int64_t t = tc.now_ns();
    ASSERT_GE(t, prev);
    prev = t;
  }
}

TEST(Realtime, SetupCallsSucceedOrWarnInAThread) {
  // In a separate thread, so the scheduling class and affinity of the test
  // process itself are left alone.
  std::thread t([] {
    expectOkOrWarning(pinToCpu(0), "pin 0");
    expectOkOrWarning(setFifoPriority(10), "fifo 10");
    expectOkOrWarning(prefaultStack(64 * 1024), "prefault");
  });
  t.join();
  expectOkOrWarning(lockMemory(), "mlockall");
  munlockall();
}

TEST(Realtime, BadArgumentsWarnNotAbort) {
  std::thread t([] {
    const RtResult a = pinToCpu(100000);
    EXPECT_FALSE(a.ok);
    expectOkOrWarning(a, "pin 100000");
    const RtResult b = setFifoPriority(1000);
    EXPECT_FALSE(b.ok);
    expectOkOrWarning(b, "fifo 1000");
    EXPECT_NE(std::strstr(b.message, "1000"), nullptr);
    const RtResult c = prefaultStack(size_t(1) << 40);
    EXPECT_FALSE(c.ok);
    expectOkOrWarning(c, "prefault 1 TiB");
  });
  t.join();
  EXPECT_GE(usableCpus(), 1);
}

}  // namespace
}  // namespace omnileap::platform
