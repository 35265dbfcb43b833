// A fixed-length delay of whole ticks: push one value per tick, read the
// value pushed `delay` ticks ago (delay 0: the value just pushed). Models
// the latency between the robot and its controller (sensor data arriving
// late, a command acted on late) in whole bus cycles. No heap.
//
// Before `delay` values have been pushed since restart(), the oldest value
// pushed stands in for the missing history, so a fresh line acts at once on
// its first value and a value that changes at tick n reaches the output at
// tick n + delay exactly.
#pragma once

namespace omnileap::hil {

inline constexpr int kMaxDelayTicks = 4;

template <typename T>
class DelayLine {
 public:
  // delay is clamped to 0..kMaxDelayTicks.
  explicit DelayLine(int delay = 0) : delay_(delay < 0 ? 0 : (delay > kMaxDelayTicks ? kMaxDelayTicks : delay)) {}
  int delay() const { return delay_; }
  void restart() { count_ = 0; }
  // Push this tick's value and return the value of `delay` ticks ago.
  const T& push(const T& v) {
    if (count_ == 0) {
      for (T& slot : buf_) slot = v;
    } else {
      head_ = (head_ + 1) % kLen;
      buf_[head_] = v;
    }
    if (count_ < kLen) ++count_;
    return out();
  }
  // The value of `delay` ticks ago (valid after the first push).
  const T& out() const { return buf_[(head_ + kLen - delay_) % kLen]; }

 private:
  static constexpr int kLen = kMaxDelayTicks + 1;
  T buf_[kLen] = {};
  int head_ = 0;
  int count_ = 0;
  int delay_ = 0;
};

}  // namespace omnileap::hil
