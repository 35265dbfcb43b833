// The time source of the stage timing: CLOCK_MONOTONIC, or with --tsc the
// calibrated TSC (platform/tsc.hpp), falling back to CLOCK_MONOTONIC with a
// one-line warning when the TSC is not usable. Owns both clocks, no heap.
#pragma once

#include "platform/clock.hpp"
#include "platform/tsc.hpp"

namespace omnileap::fwrt {

class ClockChoice {
 public:
  // use_tsc: calibrate the TSC (20 ms busy wait) and use it if it advances.
  // Warnings on stderr as "<prog>: warning: ...".
  void choose(bool use_tsc, const char* prog);
  platform::Clock& clock() { return tsc_on_ ? static_cast<platform::Clock&>(tsc_) : mono_; }
  // "CLOCK_MONOTONIC" or "TSC (<GHz> GHz)", for reports.
  const char* name() const { return name_; }

 private:
  platform::MonotonicClock mono_;
  platform::TscClock tsc_{platform::TscCalibration{}};
  bool tsc_on_ = false;
  char name_[64] = "CLOCK_MONOTONIC";
};

}  // namespace omnileap::fwrt
