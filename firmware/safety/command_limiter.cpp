#include "firmware/safety/command_limiter.hpp"

#include <cmath>

namespace omnileap::fw {

namespace {

double clampTo(double x, double lo, double hi, bool& clamped) {
  if (x < lo) {
    clamped = true;
    return lo;
  }
  if (x > hi) {
    clamped = true;
    return hi;
  }
  return x;
}

bool finite(const JointCommand& c) {
  return std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.tau_ff);
}

}  // namespace

JointCommand dampedJoint(int joint, const config::SafetyParams& p, const config::JointLimits& lim) {
  const int k = joint % kJointsPerLeg;
  JointCommand c;
  bool unused = false;
  c.q_ref = clampTo(0.0, lim.q_min[k], lim.q_max[k], unused);
  c.kd = p.safe_kd;
  return c;
}

void dampedCommand(ActuatorCommand& out, const config::SafetyParams& p, const config::JointLimits& lim) {
  for (int j = 0; j < kNumJoints; ++j) out.joint[j] = dampedJoint(j, p, lim);
}

bool withinLimits(int joint, const JointCommand& c, const config::SafetyParams& p, const config::JointLimits& lim) {
  const int k = joint % kJointsPerLeg;
  return finite(c) && c.q_ref >= lim.q_min[k] && c.q_ref <= lim.q_max[k] && std::fabs(c.qd_ref) <= lim.qd_max[k] &&
         c.kp >= 0.0 && c.kp <= p.kp_max && c.kd >= 0.0 && c.kd <= p.kd_max && std::fabs(c.tau_ff) <= lim.tau_max[k];
}

LimitReport limitCommand(ActuatorCommand& cmd, const config::SafetyParams& p, const config::JointLimits& lim) {
  LimitReport rep;
  for (int j = 0; j < kNumJoints; ++j) {
    JointCommand& c = cmd.joint[j];
    if (!finite(c)) {
      c = dampedJoint(j, p, lim);
      ++rep.non_finite;
      continue;
    }
    const int k = j % kJointsPerLeg;
    bool cl = false;
    c.q_ref = clampTo(c.q_ref, lim.q_min[k], lim.q_max[k], cl);
    c.qd_ref = clampTo(c.qd_ref, -lim.qd_max[k], lim.qd_max[k], cl);
    c.kp = clampTo(c.kp, 0.0, p.kp_max, cl);
    c.kd = clampTo(c.kd, 0.0, p.kd_max, cl);
    c.tau_ff = clampTo(c.tau_ff, -lim.tau_max[k], lim.tau_max[k], cl);
    if (cl) ++rep.clamped;
  }
  return rep;
}

}  // namespace omnileap::fw
