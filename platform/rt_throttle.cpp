#include "platform/rt_throttle.hpp"

#include <cstdio>

namespace omnileap::platform {

namespace {
bool readLong(const char* path, long long& v) {
  FILE* f = std::fopen(path, "r");
  if (!f) return false;
  const bool ok = std::fscanf(f, "%lld", &v) == 1;
  std::fclose(f);
  return ok;
}
}  // namespace

RtBandwidth rtBandwidth() {
  RtBandwidth b;
  long long rt = 0, per = 0;
  if (!readLong("/proc/sys/kernel/sched_rt_runtime_us", rt) || !readLong("/proc/sys/kernel/sched_rt_period_us", per))
    return b;
  b.known = true;
  b.unlimited = rt < 0;
  b.runtime_us = rt;
  b.period_us = per;
  return b;
}

}  // namespace omnileap::platform
