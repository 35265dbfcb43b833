#include "hil/emulator/fault_spec.hpp"
#include "platform/parse_number.hpp"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace omnileap::hil {

namespace {

struct KindInfo {
  FaultKind kind;
  const char* name;
  const char* keys;  // the keys it takes, for the messages
};
constexpr KindInfo kKinds[] = {
    {FaultKind::kDrop, "drop", "motor or bus, at, for"},
    {FaultKind::kCorrupt, "corrupt", "bus, rate, at, for"},
    {FaultKind::kImu, "imu", "stop|nan|saturate, at, for"},
    {FaultKind::kBusOff, "busoff", "bus, at, for"},
    {FaultKind::kDelay, "delay", "motor, ms, at, for"},
    {FaultKind::kFlood, "flood", "bus, fpt or fps, at, for"},
    {FaultKind::kForge, "forge", "motor, q, at, for"},
};

constexpr uint32_t kFloodId = 0x7EF;  // no protocol of the robot uses it

bool setErr(char* err, size_t cap, const char* text, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
bool setErr(char* err, size_t cap, const char* text, const char* fmt, ...) {
  int n = std::snprintf(err, cap, "--fault '%s': ", text);
  if (n < 0 || size_t(n) >= cap) return false;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(err + n, cap - size_t(n), fmt, ap);
  va_end(ap);
  return false;
}

// The one strict number parser (platform/parse_number.hpp): the whole
// string, base 10 / finite, in [lo, hi].
bool parseInt(const char* v, long lo, long hi, long& out) {
  long long x = 0;
  if (platform::parseWhole(v, lo, hi, x) != platform::NumError::kOk) return false;
  out = long(x);
  return true;
}

bool parseReal(const char* v, double lo, double hi, double& out) {
  return platform::parseReal(v, lo, hi, out) == platform::NumError::kOk;
}

// "2.5s" / "300ms" -> ticks (1 ms each), in [0, 1e9] ticks; whole ticks only.
bool parseTime(const char* v, int64_t& ticks) {
  const size_t n = std::strlen(v);
  char num[64];
  double scale = 0.0;
  if (n > 2 && std::strcmp(v + n - 2, "ms") == 0) {
    scale = 1.0;
    if (n - 2 >= sizeof num) return false;
    std::memcpy(num, v, n - 2);
    num[n - 2] = '\0';
  } else if (n > 1 && v[n - 1] == 's') {
    scale = 1000.0;
    if (n - 1 >= sizeof num) return false;
    std::memcpy(num, v, n - 1);
    num[n - 1] = '\0';
  } else {
    return false;
  }
  double x = 0.0;
  if (!parseReal(num, 0.0, 1e9 / scale, x)) return false;
  const double t = x * scale;
  if (std::fabs(t - std::round(t)) > 1e-6) return false;  // not a whole number of 1 ms ticks
  ticks = int64_t(std::llround(t));
  return true;
}

}  // namespace

const char* const kFaultSpecUsage = R"(  SPEC = KIND[:key=value,...]; every KIND also takes at=TIME (start; default 0, the first
  model tick) and for=TIME (then cleared; default: to the end); TIME = 2.5s or 300ms
  (1 model tick = 1 ms). J = joint 0..11 (leg-major: abad, hip, knee), B = bus 0..3 (4 = IMU bus)
    drop:motor=J | drop:bus=B      drop the replies of joint J / of every motor on bus B
    corrupt:bus=B[,rate=R]         replies on bus B unparseable (DLC 3), each with probability R
    imu:stop | imu:nan | imu:saturate   IMU silent / zero-norm quaternion / full scale
    busoff:bus=B                   bus B bus-off (error frame, then nothing passes)
    delay:motor=J,ms=D             replies of joint J D ms (1..16) late
    flood:bus=B,fpt=N | fps=N      N unknown frames (ID 0x7EF) per tick / per second on bus B
    forge:motor=J,q=RAD            joint J reports position RAD
  e.g. --fault drop:motor=4,at=2.5s  --fault corrupt:bus=1,rate=0.01  --fault imu:stop,at=3s
)";

const char* faultKindName(FaultKind k) {
  for (const KindInfo& i : kKinds)
    if (i.kind == k) return i.name;
  return "?";
}

bool parseFaultSpec(const char* text, FaultSpec& out, char* err, size_t cap) {
  out = FaultSpec{};
  if (!text || !*text) return setErr(err, cap, text ? text : "", "empty (try drop:motor=4,at=2.5s)");
  char buf[256];
  if (std::strlen(text) >= sizeof buf) return setErr(err, cap, "...", "longer than %zu characters", sizeof buf - 1);
  std::strcpy(buf, text);
  char* items = std::strchr(buf, ':');
  if (items) *items++ = '\0';
  const KindInfo* kind = nullptr;
  for (const KindInfo& i : kKinds)
    if (std::strcmp(buf, i.name) == 0) kind = &i;
  if (!kind)
    return setErr(err, cap, text, "unknown fault '%s' (one of drop, corrupt, imu, busoff, delay, flood, forge)", buf);
  out.kind = kind->kind;
  bool seen_motor = false, seen_bus = false, seen_at = false, seen_for = false, seen_rate = false, seen_ms = false,
       seen_flood = false, seen_q = false;
  bool first = true;
  for (char* it = items; it && *it;) {
    char* comma = std::strchr(it, ',');
    if (comma) *comma = '\0';
    char* eq = std::strchr(it, '=');
    if (!eq) {
      if (!(first && out.kind == FaultKind::kImu)) {
        if (!*it) return setErr(err, cap, text, "empty item");
        return setErr(err, cap, text, "'%s' is not key=value (%s takes %s)", it, kind->name, kind->keys);
      }
      if (std::strcmp(it, "stop") == 0) out.imu = ImuFault::kStopped;
      else if (std::strcmp(it, "nan") == 0) out.imu = ImuFault::kNaN;
      else if (std::strcmp(it, "saturate") == 0) out.imu = ImuFault::kSaturated;
      else return setErr(err, cap, text, "unknown IMU fault '%s' (stop, nan or saturate)", it);
    } else {
      *eq = '\0';
      const char* key = it;
      const char* v = eq + 1;
      auto once = [&](bool& seen) {
        if (seen) return false;
        seen = true;
        return true;
      };
      auto allowed = [&](bool ok) {
        return ok ? true : setErr(err, cap, text, "%s takes no '%s' (it takes %s)", kind->name, key, kind->keys);
      };
      const FaultKind k = out.kind;
      long n = 0;
      if (std::strcmp(key, "motor") == 0) {
        if (!allowed(k == FaultKind::kDrop || k == FaultKind::kDelay || k == FaultKind::kForge)) return false;
        if (!once(seen_motor)) return setErr(err, cap, text, "motor given twice");
        if (!parseInt(v, 0, kNumJoints - 1, n))
          return setErr(err, cap, text, "motor takes a joint index from 0 to %d, not '%s'", kNumJoints - 1, v);
        out.motor = int(n);
      } else if (std::strcmp(key, "bus") == 0) {
        if (!allowed(k == FaultKind::kDrop || k == FaultKind::kCorrupt || k == FaultKind::kBusOff ||
                     k == FaultKind::kFlood))
          return false;
        if (!once(seen_bus)) return setErr(err, cap, text, "bus given twice");
        const long hi = k == FaultKind::kDrop || k == FaultKind::kCorrupt ? config::kNumCanBuses - 1 : kEmuBuses - 1;
        if (!parseInt(v, 0, hi, n))
          return setErr(err, cap, text, "bus takes a bus from 0 to %ld%s, not '%s'", hi,
                        hi == kEmuBuses - 1 ? " (4 = the IMU bus)" : " (a motor bus)", v);
        out.bus = int(n);
      } else if (std::strcmp(key, "at") == 0) {
        if (!once(seen_at)) return setErr(err, cap, text, "at given twice");
        if (!parseTime(v, out.at_tick))
          return setErr(err, cap, text, "at takes a time like 2.5s or 300ms (whole ms, >= 0), not '%s'", v);
      } else if (std::strcmp(key, "for") == 0) {
        if (!once(seen_for)) return setErr(err, cap, text, "for given twice");
        if (!parseTime(v, out.for_ticks) || out.for_ticks < 1)
          return setErr(err, cap, text, "for takes a duration like 0.5s or 20ms (whole ms, >= 1 ms), not '%s'", v);
      } else if (std::strcmp(key, "rate") == 0) {
        if (!allowed(k == FaultKind::kCorrupt)) return false;
        if (!once(seen_rate)) return setErr(err, cap, text, "rate given twice");
        if (!parseReal(v, 0.0, 1.0, out.rate) || out.rate <= 0.0)
          return setErr(err, cap, text, "rate takes a probability in (0, 1], not '%s'", v);
      } else if (std::strcmp(key, "ms") == 0) {
        if (!allowed(k == FaultKind::kDelay)) return false;
        if (!once(seen_ms)) return setErr(err, cap, text, "ms given twice");
        if (!parseInt(v, 1, kMaxReplyDelayTicks, n))
          return setErr(err, cap, text, "ms takes a delay from 1 to %d ms, not '%s'", kMaxReplyDelayTicks, v);
        out.delay_ticks = int(n);
      } else if (std::strcmp(key, "fpt") == 0 || std::strcmp(key, "fps") == 0) {
        if (!allowed(k == FaultKind::kFlood)) return false;
        if (!once(seen_flood)) return setErr(err, cap, text, "give one of fpt, fps");
        const bool per_tick = key[2] == 't';
        if (!parseInt(v, 1, per_tick ? 10000 : 10000000, n))
          return setErr(err, cap, text, "%s takes frames per %s from 1 to %d, not '%s'", key,
                        per_tick ? "tick" : "second", per_tick ? 10000 : 10000000, v);
        out.frames_per_tick = per_tick ? double(n) : double(n) / 1000.0;
      } else if (std::strcmp(key, "q") == 0) {
        if (!allowed(k == FaultKind::kForge)) return false;
        if (!once(seen_q)) return setErr(err, cap, text, "q given twice");
        if (!parseReal(v, -100.0, 100.0, out.q))
          return setErr(err, cap, text, "q takes a position in rad from -100 to 100, not '%s'", v);
      } else {
        return setErr(err, cap, text, "unknown key '%s' (%s takes %s)", key, kind->name, kind->keys);
      }
    }
    first = false;
    if (!comma) break;
    it = comma + 1;
    if (!*it) return setErr(err, cap, text, "trailing ','");
  }
  // Required items.
  switch (out.kind) {
    case FaultKind::kDrop:
      if (seen_motor == seen_bus) return setErr(err, cap, text, "drop takes one of motor=J, bus=B");
      break;
    case FaultKind::kCorrupt:
    case FaultKind::kBusOff:
      if (!seen_bus) return setErr(err, cap, text, "%s needs bus=B", kind->name);
      break;
    case FaultKind::kImu:
      if (out.imu == ImuFault::kNone) return setErr(err, cap, text, "imu needs a mode: imu:stop, imu:nan or imu:saturate");
      break;
    case FaultKind::kDelay:
      if (!seen_motor || !seen_ms) return setErr(err, cap, text, "delay needs motor=J and ms=D");
      break;
    case FaultKind::kFlood:
      if (!seen_bus || !seen_flood) return setErr(err, cap, text, "flood needs bus=B and fpt=N or fps=N");
      break;
    case FaultKind::kForge:
      if (!seen_motor || !seen_q) return setErr(err, cap, text, "forge needs motor=J and q=RAD");
      break;
  }
  return true;
}

void formatFaultSpec(const FaultSpec& f, char* out, size_t cap) {
  int n = std::snprintf(out, cap, "%s", faultKindName(f.kind));
  auto add = [&](const char* fmt, auto... v) {
    if (n < 0 || size_t(n) >= cap) return;
    n += std::snprintf(out + n, cap - size_t(n), fmt, v...);
  };
  const char* sep = ":";
  if (f.kind == FaultKind::kImu) {
    add("%s%s", sep, f.imu == ImuFault::kStopped ? "stop" : f.imu == ImuFault::kNaN ? "nan" : "saturate");
    sep = ",";
  }
  if (f.motor >= 0) {
    add("%smotor=%d", sep, f.motor);
    sep = ",";
  }
  if (f.bus >= 0) {
    add("%sbus=%d", sep, f.bus);
    sep = ",";
  }
  if (f.kind == FaultKind::kCorrupt) add(",rate=%g", f.rate);
  if (f.kind == FaultKind::kDelay) add(",ms=%d", f.delay_ticks);
  if (f.kind == FaultKind::kFlood) add(",fpt=%g", f.frames_per_tick);
  if (f.kind == FaultKind::kForge) add(",q=%g", f.q);
  add("%sat=%lldms", sep, (long long)f.at_tick);
  if (f.for_ticks > 0) add(",for=%lldms", (long long)f.for_ticks);
}

bool FaultInjector::add(const FaultSpec& f) {
  if (n_ >= kMax) return false;
  f_[n_] = f;
  started_[n_] = -1;
  cleared_[n_] = false;
  flood_acc_[n_] = 0.0;
  ++n_;
  return true;
}

double FaultInjector::uniform() {
  // xorshift64*: deterministic, no library state.
  rng_ ^= rng_ >> 12;
  rng_ ^= rng_ << 25;
  rng_ ^= rng_ >> 27;
  return double((rng_ * 0x2545F4914F6CDD1Dull) >> 11) * 0x1.0p-53;
}

void FaultInjector::apply(ActuatorEmulator& emu, const FaultSpec& f, bool on) {
  const actuator::ActuatorBusMap& map = emu.busMap();
  switch (f.kind) {
    case FaultKind::kDrop:
      for (int j = 0; j < kNumJoints; ++j)
        if (j == f.motor || (f.bus >= 0 && map.joint(j).bus == f.bus)) emu.setDropReplies(j, on);
      break;
    case FaultKind::kCorrupt:
    case FaultKind::kFlood:
      break;  // per tick, in beforeTick()
    case FaultKind::kImu:
      emu.setImuFault(on ? f.imu : ImuFault::kNone);
      break;
    case FaultKind::kBusOff:
      if (on) emu.setBusOff(f.bus);
      else emu.clearBusOff(f.bus);
      break;
    case FaultKind::kDelay:
      emu.setReplyDelay(f.motor, on ? f.delay_ticks : 0);
      break;
    case FaultKind::kForge:
      emu.setForgedPosition(f.motor, on, f.q);
      break;
  }
}

void FaultInjector::beforeTick(ActuatorEmulator& emu) {
  const int64_t t = emu.ticks() - origin_;
  for (int i = 0; i < n_; ++i) {
    const FaultSpec& f = f_[i];
    if (cleared_[i]) continue;
    if (started_[i] < 0) {
      if (t < f.at_tick) continue;
      started_[i] = t;
      apply(emu, f, true);
    }
    if (f.for_ticks > 0 && t >= started_[i] + f.for_ticks) {
      apply(emu, f, false);
      cleared_[i] = true;
      continue;
    }
    if (f.kind == FaultKind::kCorrupt) {
      // One draw per reply of this tick (one per motor on the bus).
      int k = 0;
      for (int j = 0; j < kNumJoints; ++j)
        if (emu.busMap().joint(j).bus == f.bus && uniform() < f.rate) ++k;
      if (k > 0) emu.corruptNextReplies(f.bus, k);
    } else if (f.kind == FaultKind::kFlood) {
      flood_acc_[i] += f.frames_per_tick;
      can::CanFrame fr;
      fr.id = kFloodId;
      fr.dlc = 8;
      while (flood_acc_[i] >= 1.0) {
        flood_acc_[i] -= 1.0;
        fr.data[0] = uint8_t(flood_frames_ & 0xFF);
        if (can::accepted(emu.injectFrame(f.bus, fr))) ++flood_frames_;
      }
    }
  }
}

}  // namespace omnileap::hil
