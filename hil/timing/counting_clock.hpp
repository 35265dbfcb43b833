// A Clock that also reads the thread's instruction counter (pmu.hpp) at
// every read: the scheduler reads its clock once at the start of a tick and
// once after every stage, so the differences of consecutive reads are the
// instructions each stage retired in this very run. Without a PMU it is the
// wrapped clock and counts nothing. The counter opens on the first read, i.e.
// on the thread that runs the scheduler. Fixed storage, no heap.
#pragma once

#include <cstdint>

#include "hil/timing/pmu.hpp"
#include "platform/clock.hpp"

namespace omnileap::hil::timing {

class CountingClock final : public platform::Clock {
 public:
  static constexpr int kMaxReads = 24;

  CountingClock(platform::Clock& inner, bool count) : inner_(inner), count_(count) {}
  int64_t now_ns() override {
    const int64_t t = inner_.now_ns();
    if (count_) {
      if (!counter_.isOpen() && !counter_.open()) count_ = false;
      if (count_ && n_ < kMaxReads) reads_[n_++] = counter_.read();
    }
    return t;
  }
  bool counting() const { return count_; }
  // Reads since the last restart() and the counter value at read i.
  int reads() const { return n_; }
  int64_t readAt(int i) const { return reads_[i]; }
  void restart() { n_ = 0; }

 private:
  platform::Clock& inner_;
  bool count_;
  InstructionCounter counter_;
  int64_t reads_[kMaxReads] = {};
  int n_ = 0;
};

}  // namespace omnileap::hil::timing
