#include "control/jump/torque_limit.hpp"

#include <algorithm>
#include <cmath>

namespace omnileap::jump {

double commandedTorque(const JointCommand& c, double q, double qd) {
  return c.kp * (c.q_ref - q) + c.kd * (c.qd_ref - qd) + c.tau_ff;
}

int limitCommandedTorque(ActuatorCommand& cmd, const Vec12& q, const Vec12& qd, double margin) {
  int limited = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    JointCommand& c = cmd.joint[j];
    if (!std::isfinite(q[j]) || !std::isfinite(qd[j])) continue;
    const double lim = margin * config::kRobot.limits.tau_max[j % kJointsPerLeg];
    const double pd = c.kp * (c.q_ref - q[j]) + c.kd * (c.qd_ref - qd[j]);
    if (std::abs(pd) <= lim) {
      const double ff = std::clamp(c.tau_ff, -lim - pd, lim - pd);
      if (ff != c.tau_ff) ++limited;
      c.tau_ff = ff;
      continue;
    }
    const double s = lim / std::abs(pd);
    c.q_ref = q[j] + s * (c.q_ref - q[j]);
    c.qd_ref = qd[j] + s * (c.qd_ref - qd[j]);
    c.tau_ff = 0.0;
    ++limited;
  }
  return limited;
}

}  // namespace omnileap::jump
