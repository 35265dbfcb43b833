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
}  // namespace

const char* describeSafe(const fw::FirmwareApp& app, char* out, size_t cap) {
  const fw::SafetySupervisor& s = app.supervisor();
  size_t len = 0;
  out[0] = '\0';
  append(out, cap, &len, "%s", fw::faultName(s.firstCause()));
  if (app.controller().status().phase == jump::Phase::kSafe)
    append(out, cap, &len, " (controller: %s)", jump::toString(app.controller().status().safe_reason));
  if (s.faultJoint() >= 0) append(out, cap, &len, " (joint %s)", actuator::jointName(s.faultJoint()));
  if (s.faultBus() >= 0) append(out, cap, &len, " (bus %d)", int(s.faultBus()));
  append(out, cap, &len, " at tick %lld", (long long)s.safeSinceTick());
  return out;
}

const char* startupFailure(const fw::FirmwareApp& app, char* out, size_t cap) {
  size_t len = 0;
  out[0] = '\0';
  append(out, cap, &len, "start-up failed at tick %lld: %s", (long long)app.tickIndex(), app.startup().faultText());
  if (app.io().lastImuTick() < 0)
    append(out, cap, &len, "; no IMU sample ever arrived on bus %d", int(config::kImuCan.bus));
  return out;
}

}  // namespace omnileap::fwrt
