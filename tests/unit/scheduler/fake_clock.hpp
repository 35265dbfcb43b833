// A scripted clock: time moves only when a fake stage "costs" something or
// the test sets it, so every duration the scheduler measures is known exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "platform/clock.hpp"

namespace omnileap::fw::test {

class FakeClock final : public platform::Clock {
 public:
  int64_t now_ns() override { return now_; }
  void advance(int64_t ns) { now_ += ns; }
  void set(int64_t ns) { now_ = ns; }

 private:
  int64_t now_ = 0;
};

// A stage whose k-th run costs costs[k % size] ns on the fake clock.
struct FakeStage {
  FakeClock* clock = nullptr;
  std::vector<int64_t> costs{0};
  int runs = 0;
  std::vector<uint64_t> ran_on_ticks;  // filled by the test through tick_of
  const uint64_t* tick_of = nullptr;

  static void run(void* p) {
    auto* s = static_cast<FakeStage*>(p);
    s->clock->advance(s->costs[size_t(s->runs) % s->costs.size()]);
    if (s->tick_of) s->ran_on_ticks.push_back(*s->tick_of);
    ++s->runs;
  }
};

}  // namespace omnileap::fw::test
