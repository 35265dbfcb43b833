#include "drill.hpp"

#include <cmath>
#include <cstdio>

#include "firmware/runtime/describe.hpp"
#include "firmware/safety/command_limiter.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fwsim {

namespace {
// One step of a field's wire encoding (bits over the protocol's range), in
// joint space: a command clamped to a limit may decode that far past it.
double step(double lo, double hi, int bits) { return (hi - lo) / double((1 << bits) - 1); }

bool inRange(double v, const FieldRange& r, double tol) { return std::isfinite(v) && v >= r.lo - tol && v <= r.hi + tol; }
}  // namespace

void Drill::onCommand(void* self, int joint, const JointCommand& c) {
  auto* d = static_cast<Drill*>(self);
  static const CommandBounds b = fw::safetyBounds(config::kSafety, config::kRobot.limits);
  const config::ActuatorProtocol& p = config::kProtocol;
  const double ratio = config::kCanMap.joint[joint].extra_ratio;
  const JointCommandBounds& r = b.joint[joint % kJointsPerLeg];
  // Joint = motor / ratio for positions and velocities, torque x ratio.
  const double tq = 1.5 * step(p.p_min, p.p_max, 16) / ratio, tqd = 1.5 * step(p.v_min, p.v_max, 12) / ratio;
  const double tkp = 1.5 * step(p.kp_min, p.kp_max, 12) * ratio * ratio;
  const double tkd = 1.5 * step(p.kd_min, p.kd_max, 12) * ratio * ratio;
  const double ttau = 1.5 * step(p.t_min, p.t_max, 12) * ratio;
  ++d->frames;
  ++d->frames_in_tick;
  const bool ok = inRange(c.q_ref, r.q_ref, tq) && inRange(c.qd_ref, r.qd_ref, tqd) && inRange(c.kp, r.kp, tkp) &&
                  inRange(c.kd, r.kd, tkd) && inRange(c.tau_ff, r.tau_ff, ttau);
  if (!ok) ++d->out_of_limit;
  const bool damped = std::fabs(c.kp) <= tkp && std::fabs(c.tau_ff) <= ttau &&
                      std::fabs(c.kd - config::kSafety.safe_kd) <= tkd && std::fabs(c.qd_ref) <= tqd;
  if (damped) ++d->damped_in_tick;
}

void Drill::beforeModelTick(hil::ActuatorEmulator& emu, const fw::FirmwareApp& app) {
  // damped_in_tick counts the frames the model read in its last tick: those
  // of firmware tick `tick - 1` (the model reads a tick's frames after it).
  bool started = false;
  for (int i = 0; i < faults.size(); ++i) started = started || faults.startedTick(i) >= 0;
  if (started && first_damped_tick < 0 && frames_in_tick > 0 && damped_in_tick == frames_in_tick)
    first_damped_tick = tick - 1;
  damped_in_tick = 0;
  frames_in_tick = 0;
  if (safe_tick < 0 && app.supervisor().safe()) safe_tick = app.supervisor().safeSinceTick();
  faults.beforeTick(emu);
  for (int i = 0; i < faults.size(); ++i)
    if (!phase_at_fault[i] && faults.startedTick(i) >= 0)
      phase_at_fault[i] = app.mode() == fw::AppMode::kRun ? jump::toString(app.controller().status().phase)
                                                          : fw::appModeName(app.mode());
  ++tick;
}

void Drill::report(const char* prog, const fw::FirmwareApp& app) const {
  for (int i = 0; i < faults.size(); ++i) {
    char spec[128];
    hil::formatFaultSpec(faults.spec(i), spec, sizeof spec);
    std::printf("%s: drill %s: fault at tick %lld (phase %s); ", prog, spec, (long long)faults.startedTick(i),
                phase_at_fault[i] ? phase_at_fault[i] : "-");
    if (safe_tick >= 0) {
      char why[fwrt::kDescribeCap];
      std::printf("safe state at tick %lld (%s); ", (long long)safe_tick, fwrt::describeSafe(app, why, sizeof why));
    } else if (app.mode() == fw::AppMode::kFailed) {
      char why[fwrt::kDescribeCap];
      std::printf("start-up failed (%s); ", fwrt::startupFailure(app, why, sizeof why));
    } else {
      std::printf("safe state never; ");
    }
    if (first_damped_tick >= 0) std::printf("first damped frame at tick %lld; ", (long long)first_damped_tick);
    else std::printf("no damped frame; ");
    std::printf("out-of-limit frames %llu of %llu\n", (unsigned long long)out_of_limit, (unsigned long long)frames);
  }
}

}  // namespace omnileap::fwsim
