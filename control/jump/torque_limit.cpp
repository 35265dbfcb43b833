#include "control/jump/torque_limit.hpp"

#include <algorithm>
#include <cmath>

namespace omnileap::jump {

double commandedTorque(const JointCommand& c, double q, double qd) {
  return c.kp * (c.q_ref - q) + c.kd * (c.qd_ref - qd) + c.tau_ff;
}

int limitCommandedTorque(ActuatorCommand& cmd, const Vec12& q, const Vec12& qd, double margin, double lookahead_s) {
  int limited = 0;
  const double T = std::isfinite(lookahead_s) && lookahead_s > 0.0 ? lookahead_s : 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    JointCommand& c = cmd.joint[j];
    if (!std::isfinite(q[j]) || !std::isfinite(qd[j])) continue;
    const double lim = margin * config::kRobot.limits.tau_max[j % kJointsPerLeg];
    // PD torque at the measured state and at q + qd T (the joint moving on
    // at its measured rate): pd_T = pd - kp qd T.
    const double pd = c.kp * (c.q_ref - q[j]) + c.kd * (c.qd_ref - qd[j]);
    const double drift = c.kp * qd[j] * T;
    const double lo = std::max(-lim, -lim + drift), hi = std::min(lim, lim + drift);  // where pd must lie
    if (pd >= lo && pd <= hi) {
      const double ff = std::clamp(c.tau_ff, std::max(-lim - pd, -lim - (pd - drift)),
                                   std::min(lim - pd, lim - (pd - drift)));
      if (ff != c.tau_ff) ++limited;
      c.tau_ff = ff;
      continue;
    }
    // The PD part alone leaves the limit at one end: scale its targets'
    // offsets from the measured state by s in [0, 1] (direction kept) so
    // that s pd is the point of [lo, hi] nearest to pd; tau_ff = 0. When
    // the drift alone is beyond twice the limit ([lo, hi] empty) the
    // targets go to the measured state (s = 0).
    double s = 0.0;
    if (lo <= hi && pd != 0.0) s = std::clamp(std::clamp(pd, lo, hi) / pd, 0.0, 1.0);
    c.q_ref = q[j] + s * (c.q_ref - q[j]);
    c.qd_ref = qd[j] + s * (c.qd_ref - qd[j]);
    c.tau_ff = 0.0;
    ++limited;
  }
  return limited;
}

}  // namespace omnileap::jump
