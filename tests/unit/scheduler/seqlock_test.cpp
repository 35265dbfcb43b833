// The lock-free counter snapshot is never torn: a writer thread runs the
// scheduler (fake clock, scripted costs) while a reader thread takes
// snapshots; every snapshot must satisfy invariants that only hold for the
// fields of one single update.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "fake_clock.hpp"
#include "firmware/scheduler/scheduler.hpp"

namespace omnileap::fw {
namespace {

// Cost of the k-th run (0-based): 1000 + 1000 * (k % 7) ns, so after n runs
// sum_ns = sum_{k<n} cost(k) is a known function of n.
int64_t cost(uint64_t k) { return 1000 + 1000 * int64_t(k % 7); }
int64_t expectedSum(uint64_t n) {
  int64_t s = 0;
  const uint64_t full = n / 7;
  s += int64_t(full) * (1000 * 7 + 1000 * 21);
  for (uint64_t k = full * 7; k < n; ++k) s += cost(k);
  return s;
}

struct CostStage {
  test::FakeClock* clock;
  uint64_t runs = 0;
  static void run(void* p) {
    auto* s = static_cast<CostStage*>(p);
    s->clock->advance(cost(s->runs++));
  }
};

TEST(Seqlock, ExpectedSumHelperByHand) {
  EXPECT_EQ(expectedSum(0), 0);
  EXPECT_EQ(expectedSum(1), 1000);
  EXPECT_EQ(expectedSum(3), 1000 + 2000 + 3000);
  EXPECT_EQ(expectedSum(8), 28000 + 1000);
}

TEST(Seqlock, ReaderNeverSeesATornSnapshot) {
  test::FakeClock clock;
  Scheduler s(clock, SchedulerConfig{});
  CostStage st{&clock};
  ASSERT_TRUE(s.addStage(StageDef{"s", &CostStage::run, 1, 0, 4500, OverrunPolicy::kSkippable}, &st));
  constexpr uint64_t kTicks = 300000;
  std::atomic<bool> done{false};
  std::atomic<bool> reader_started{false};
  uint64_t snapshots = 0, bad = 0, nonmonotonic = 0;

  std::thread reader([&] {
    uint64_t last_count = 0;
    reader_started.store(true, std::memory_order_release);
    do {
      StageStats x;
      s.readStage(0, x);
      ++snapshots;
      uint64_t hsum = 0;
      for (uint64_t h : x.hist) hsum += h;
      // Overruns: costs 5000, 6000, 7000 of every 7 exceed 4500.
      uint64_t over = (x.count / 7) * 3;
      for (uint64_t k = (x.count / 7) * 7; k < x.count; ++k) over += cost(k) > 4500 ? 1 : 0;
      const bool ok = hsum == x.count && x.sum_ns == expectedSum(x.count) && x.overruns == over &&
                      (x.count == 0 || x.last_ns == cost(x.count - 1));
      if (!ok) ++bad;
      if (x.count < last_count) ++nonmonotonic;
      last_count = x.count;
    } while (!done.load(std::memory_order_acquire));
  });
  // On a loaded machine the reader may start late: the writer waits for it,
  // so the two really overlap.
  while (!reader_started.load(std::memory_order_acquire)) std::this_thread::yield();
  int64_t ideal = 0;
  for (uint64_t i = 0; i < kTicks; ++i) {
    clock.set(ideal);
    ideal = s.runTick(ideal);
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_EQ(bad, 0u) << "of " << snapshots << " snapshots";
  EXPECT_EQ(nonmonotonic, 0u);
  EXPECT_GT(snapshots, 0u);
  StageStats fin;
  s.readStage(0, fin);
  EXPECT_EQ(fin.count, kTicks);
  EXPECT_EQ(fin.sum_ns, expectedSum(kTicks));
  TickStats k;
  s.readTick(k);
  EXPECT_EQ(k.ticks, kTicks);
}

}  // namespace
}  // namespace omnileap::fw
