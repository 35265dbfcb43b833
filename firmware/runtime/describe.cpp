#include "firmware/runtime/describe.hpp"

#include <cstdarg>
#include <cstdio>

#include "drivers/actuator/actuator_bus_map.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fwrt {

namespace {
// Appends to out[0..cap) at *len; a full buffer keeps what fits.
void append(char* out, size_t cap, size_t* len, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
void append(char* out, size_t cap, size_t* len, const char* fmt, ...) {
  if (*len + 1 >= cap) return;
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(out + *len, cap - *len, fmt, ap);
  va_end(ap);
  if (n > 0) *len = (*len + size_t(n) < cap) ? *len + size_t(n) : cap - 1;
}

// Input that did not parse, per bus (a garbage-streaming adapter): the
// likely reason for an overrun or a silent motor.
void appendBusTrouble(const fw::FirmwareApp& app, char* out, size_t cap, size_t* len) {
  for (int b = 0; b < fw::kIoBuses; ++b) {
    const can::BusCounters* c = app.io().busCounters(b);
    if (c && c->malformed > 0)
      append(out, cap, len, "; bus %d: %llu malformed inputs (%s)", b, (unsigned long long)c->malformed,
             app.io().busError(b)[0] ? app.io().busError(b) : "unparseable data from the bus");
  }
}
}  // namespace

const char* describeSafe(const fw::FirmwareApp& app, char* out, size_t cap) {
  const fw::SafetySupervisor& s = app.supervisor();
  size_t len = 0;
  out[0] = '\0';
  const uint32_t first = s.firstCause();
  append(out, cap, &len, "%s", fw::faultName(first));
  if ((first & fw::kFaultOverrun) && app.overrunStage() >= 0)
    append(out, cap, &len, " (%s over its budget %u ticks in a row)", app.scheduler().stage(app.overrunStage()).name,
           unsigned(config::kTiming.max_consecutive_overruns));
  if ((first & fw::kFaultControllerSafe) && app.controller().status().phase == jump::Phase::kSafe)
    append(out, cap, &len, " (controller: %s)", jump::toString(app.controller().status().safe_reason));
  if (s.faultJoint() >= 0 && !(first & (fw::kFaultAdapterLost | fw::kFaultBusOff)))
    append(out, cap, &len, " (joint %s)", actuator::jointName(s.faultJoint()));
  if (s.faultBus() >= 0) {
    append(out, cap, &len, " (bus %d", int(s.faultBus()));
    const char* e = app.io().busError(s.faultBus());
    if ((first & fw::kFaultAdapterLost) && e[0]) append(out, cap, &len, ": %s", e);
    append(out, cap, &len, ")");
  }
  append(out, cap, &len, " at tick %lld", (long long)s.safeSinceTick());
  appendBusTrouble(app, out, cap, &len);
  return out;
}

const char* startupFailure(const fw::FirmwareApp& app, char* out, size_t cap) {
  size_t len = 0;
  out[0] = '\0';
  const int64_t t = app.failedTick() >= 0 ? app.failedTick() : app.tickIndex();
  // A lost adapter is the cause of the silence the start-up saw: named first.
  for (int b = 0; b < fw::kIoBuses; ++b)
    if (app.io().busLost(b)) {
      const char* e = app.io().busError(b);
      append(out, cap, &len, "adapter lost (bus %d%s%s); ", b, e[0] ? ": " : "", e);
    }
  append(out, cap, &len, "start-up failed at tick %lld: %s", (long long)t, app.startup().faultText());
  if (app.io().lastImuTick() < 0)
    append(out, cap, &len, "; no IMU sample ever arrived on bus %d", int(config::kImuCan.bus));
  appendBusTrouble(app, out, cap, &len);
  return out;
}

}  // namespace omnileap::fwrt
