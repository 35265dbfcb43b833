// The one clamp and the one damped command for actuator commands, used by
// both safe paths: the controller (control/jump/input_guard: its output
// clamp and its SAFE damping, bounds = the actuator protocol's ranges) and
// the firmware supervisor (firmware/safety/command_limiter: the last filter
// before the CAN encoder, bounds = the joint limits and kSafety's gains).
// Each caller gives its own bounds; the arithmetic is the same. Header-only,
// pure functions, no heap.
#pragma once

#include <cmath>

#include "interface/robot_io.hpp"

namespace omnileap {

struct FieldRange {
  double lo, hi;
};
// Allowed range of each field of one joint's command.
struct JointCommandBounds {
  FieldRange q_ref, qd_ref, kp, kd, tau_ff;
};
// Per joint type (abad, hip, knee); every leg uses the same three.
struct CommandBounds {
  JointCommandBounds joint[kJointsPerLeg];
};

struct CommandLimitReport {
  int clamped = 0;     // joints with at least one field clamped
  int non_finite = 0;  // joints whose command had a NaN/Inf field (replaced by the damped joint)
};

inline bool isFinite(const JointCommand& c) {
  return std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.tau_ff);
}

// x brought into [r.lo, r.hi] (x finite, lo <= hi); `clamped` set when it
// moved. Written as selects so that it compiles to min/max, not branches:
// it runs for 60 fields twice per tick.
inline double clampInto(double x, FieldRange r, bool& clamped) {
  const double lo = x < r.lo ? r.lo : x;
  const double y = lo > r.hi ? r.hi : lo;
  clamped |= (y != x);
  return y;
}

// kp = 0, qd_ref = 0, tau_ff = 0, kd = safe_kd: the joint sags softly.
// q_ref (irrelevant with kp = 0) is 0 brought into the bounds, so the damped
// frame is itself within them.
inline JointCommand dampedJoint(int joint, const CommandBounds& b, double safe_kd) {
  JointCommand c;
  bool unused = false;
  c.q_ref = clampInto(0.0, b.joint[joint % kJointsPerLeg].q_ref, unused);
  c.kd = safe_kd;
  return c;
}

inline void dampedCommand(ActuatorCommand& out, const CommandBounds& b, double safe_kd) {
  for (int j = 0; j < kNumJoints; ++j) out.joint[j] = dampedJoint(j, b, safe_kd);
}

// True when every field of c is finite and inside the bounds of joint j.
inline bool withinBounds(int joint, const JointCommand& c, const CommandBounds& b) {
  const JointCommandBounds& r = b.joint[joint % kJointsPerLeg];
  auto in = [](double x, FieldRange f) { return x >= f.lo && x <= f.hi; };
  return isFinite(c) && in(c.q_ref, r.q_ref) && in(c.qd_ref, r.qd_ref) && in(c.kp, r.kp) && in(c.kd, r.kd) &&
         in(c.tau_ff, r.tau_ff);
}

// Every field of every finite joint command clamped into the bounds; a joint
// with a non-finite field becomes dampedJoint(j, b, safe_kd).
inline CommandLimitReport limitCommand(ActuatorCommand& cmd, const CommandBounds& b, double safe_kd) {
  CommandLimitReport rep;
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const int j = leg * kJointsPerLeg + k;
      JointCommand& c = cmd.joint[j];
      if (!isFinite(c)) {
        c = dampedJoint(j, b, safe_kd);
        ++rep.non_finite;
        continue;
      }
      const JointCommandBounds& r = b.joint[k];
      bool cl = false;
      c.q_ref = clampInto(c.q_ref, r.q_ref, cl);
      c.qd_ref = clampInto(c.qd_ref, r.qd_ref, cl);
      c.kp = clampInto(c.kp, r.kp, cl);
      c.kd = clampInto(c.kd, r.kd, cl);
      c.tau_ff = clampInto(c.tau_ff, r.tau_ff, cl);
      rep.clamped += cl ? 1 : 0;
    }
  return rep;
}

}  // namespace omnileap
