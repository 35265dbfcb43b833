// Per-stage and per-tick performance counters, statically allocated inside
// the scheduler, written by the control thread only and readable from any
// thread at any time without a lock: each counter block is a seqlock.
//
// Writer (control thread): seq odd -> store the fields (relaxed atomics) ->
// seq even (release). Reader: load seq (acquire), copy the fields (relaxed),
// acquire fence, reload seq; retry while it was odd or changed. Every field
// is a std::atomic, so there is no data race in the C++ sense, and a reader
// that succeeds holds a snapshot of one single update (never a mix of two).
// The writer never waits; a reader retries at most while updates keep coming.
#pragma once

#include <atomic>
#include <cstdint>

namespace omnileap::fw {

// Histogram buckets of durations: bucket 0 = [0, 1 us), bucket i (1..14) =
// [2^(i-1) us, 2^i us), bucket 15 = [16.384 ms, inf).
inline constexpr int kHistBuckets = 16;
inline constexpr int histBucket(int64_t ns) {
  if (ns < 1000) return 0;
  int64_t us = ns / 1000;  // >= 1
  int b = 1;
  while (us >= 2 && b < kHistBuckets - 1) {
    us >>= 1;
    ++b;
  }
  return b;
}
// Lower edge of bucket b in ns (bucket 0: 0).
inline constexpr int64_t histBucketLow(int b) { return b == 0 ? 0 : (int64_t(1000) << (b - 1)); }

// Plain copy of a stage's counters, what readers get.
struct StageStats {
  uint64_t count = 0;       // runs
  int64_t last_ns = 0;
  int64_t min_ns = 0;       // 0 while count == 0
  int64_t max_ns = 0;
  int64_t sum_ns = 0;       // mean = sum_ns / count
  uint64_t hist[kHistBuckets] = {};
  uint64_t overruns = 0;    // runs longer than the budget
  uint64_t consecutive_overruns = 0;
  uint64_t skipped = 0;     // skippable runs skipped because an earlier stage of the tick overran
  double mean_ns() const { return count ? double(sum_ns) / double(count) : 0.0; }
};

// Plain copy of the tick counters.
struct TickStats {
  uint64_t ticks = 0;          // ticks run
  int64_t last_ns = 0;         // duration of the last tick (first stage start to last stage end)
  int64_t max_ns = 0;
  int64_t last_jitter_ns = 0;  // actual start - ideal start of the last tick
  int64_t max_jitter_ns = 0;
  int64_t min_jitter_ns = 0;
  uint64_t jitter_hist[kHistBuckets] = {};
  uint64_t missed = 0;         // tick slots that passed without a tick (started >= 1 period late)
  uint64_t safe_state_entries = 0;
};

// A seqlock around T's fields, stored as atomics. T must be trivially
// copyable and made of 8-byte (or smaller) integral/floating members; we
// shadow it as an array of atomic 64-bit words.
template <typename T>
class SeqlockCell {
  static_assert(sizeof(T) % sizeof(uint64_t) == 0, "T must be a whole number of 64-bit words");
  static constexpr int kWords = int(sizeof(T) / sizeof(uint64_t));

 public:
  // Writer side only (one thread).
  void write(const T& v) {
    uint64_t w[kWords];
    __builtin_memcpy(w, &v, sizeof(T));
    const uint32_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (int i = 0; i < kWords; ++i) words_[i].store(w[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }
  // Any thread. Returns the number of retries it needed.
  int read(T& out) const {
    uint64_t w[kWords];
    int retries = 0;
    for (;;) {
      const uint32_t s1 = seq_.load(std::memory_order_acquire);
      if ((s1 & 1u) == 0) {
        for (int i = 0; i < kWords; ++i) w[i] = words_[i].load(std::memory_order_relaxed);
        std::atomic_thread_fence(std::memory_order_acquire);
        if (seq_.load(std::memory_order_relaxed) == s1) break;
      }
      ++retries;
    }
    __builtin_memcpy(&out, w, sizeof(T));
    return retries;
  }
  uint32_t sequence() const { return seq_.load(std::memory_order_relaxed); }

 private:
  std::atomic<uint32_t> seq_{0};
  std::atomic<uint64_t> words_[kWords] = {};
};

}  // namespace omnileap::fw
