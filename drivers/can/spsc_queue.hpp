// Fixed-capacity single-producer single-consumer ring queue. One thread may
// push while another pops (acquire/release on the two indices); used for the
// in-process bus and for every bus's rx queue and tx backlog. No heap.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace omnileap::can {

template <typename T, size_t N>
class SpscQueue {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  static constexpr size_t kCapacity = N;

  // False (and nothing stored) when full.
  bool push(const T& v) {
    const uint32_t h = head_.load(std::memory_order_relaxed);
    const uint32_t t = tail_.load(std::memory_order_acquire);
    if (uint32_t(h - t) >= N) return false;
    buf_[h & kMask] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  // False when empty.
  bool pop(T& out) {
    const uint32_t t = tail_.load(std::memory_order_relaxed);
    const uint32_t h = head_.load(std::memory_order_acquire);
    if (h == t) return false;
    out = buf_[t & kMask];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  // Oldest element without removing it (consumer side); nullptr when empty.
  const T* front() const {
    const uint32_t t = tail_.load(std::memory_order_relaxed);
    const uint32_t h = head_.load(std::memory_order_acquire);
    return h == t ? nullptr : &buf_[t & kMask];
  }
  // Drops the oldest element (consumer side); false when empty.
  bool dropFront() {
    const uint32_t t = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == t) return false;
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  size_t size() const {
    return size_t(uint32_t(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire)));
  }
  bool empty() const { return size() == 0; }
  bool full() const { return size() >= N; }
  // Consumer side only.
  void clear() { tail_.store(head_.load(std::memory_order_acquire), std::memory_order_release); }

 private:
  static constexpr uint32_t kMask = uint32_t(N - 1);
  // Free-running 32-bit indices: the difference is the fill level even across wrap.
  std::atomic<uint32_t> head_{0};
  std::atomic<uint32_t> tail_{0};
  T buf_[N];
};

}  // namespace omnileap::can
