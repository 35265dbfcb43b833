#include "firmware/runtime/clock_choice.hpp"

#include <cstdio>

namespace omnileap::fwrt {

void ClockChoice::choose(bool use_tsc, const char* prog) {
  tsc_on_ = false;
  std::snprintf(name_, sizeof name_, "CLOCK_MONOTONIC");
  if (!use_tsc) return;
  const platform::TscCalibration cal = platform::calibrateTsc();
  if (!cal.ok) {
    std::fprintf(stderr, "%s: warning: TSC not usable: timing with CLOCK_MONOTONIC\n", prog);
    return;
  }
  if (!platform::tscInvariant())
    std::fprintf(stderr, "%s: warning: CPU reports no invariant TSC: stage times may drift\n", prog);
  tsc_ = platform::TscClock(cal);
  tsc_on_ = true;
  std::snprintf(name_, sizeof name_, "TSC (%f GHz)", 1.0 / cal.ns_per_tick);
}

}  // namespace omnileap::fwrt
