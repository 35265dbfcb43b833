#include "control/jump/input_guard.hpp"

#include <algorithm>
#include <cmath>

namespace omnileap::jump {

const char* toString(SafeReason r) {
  switch (r) {
    case SafeReason::kNone: return "none";
    case SafeReason::kNonFiniteSensor: return "non_finite_sensor";
    case SafeReason::kBadQuaternion: return "bad_quaternion";
    case SafeReason::kGyroOutOfRange: return "gyro_out_of_range";
    case SafeReason::kAccelOutOfRange: return "accel_out_of_range";
    case SafeReason::kTorqueOutOfRange: return "torque_out_of_range";
    case SafeReason::kJointOutOfRange: return "joint_out_of_range";
    case SafeReason::kJointSpeedOutOfRange: return "joint_speed_out_of_range";
    case SafeReason::kTilt: return "tilt";
    case SafeReason::kBadOutput: return "bad_output";
  }
  return "unknown";
}

SafeReason checkSensors(const SensorData& s) {
  const auto& J = config::kJump;
  const auto& L = config::kRobot.limits;
  if (!std::isfinite(s.time) || !s.joints.q.allFinite() || !s.joints.qd.allFinite() ||
      !s.joints.tau.allFinite() || !s.imu.orientation.coeffs().allFinite() || !s.imu.gyro.allFinite() ||
      !s.imu.accel.allFinite())
    return SafeReason::kNonFiniteSensor;
  if (std::abs(s.imu.orientation.norm() - 1.0) > J.max_quat_norm_error) return SafeReason::kBadQuaternion;
  if (s.imu.gyro.cwiseAbs().maxCoeff() > J.max_abs_gyro) return SafeReason::kGyroOutOfRange;
  if (s.imu.accel.cwiseAbs().maxCoeff() > J.max_abs_accel) return SafeReason::kAccelOutOfRange;
  for (int i = 0; i < kNumJoints; ++i) {
    const int j = i % kJointsPerLeg;
    if (s.joints.q[i] < L.q_min[j] - J.joint_limit_margin || s.joints.q[i] > L.q_max[j] + J.joint_limit_margin)
      return SafeReason::kJointOutOfRange;
    if (std::abs(s.joints.qd[i]) > 1.5 * L.qd_max[j]) return SafeReason::kJointSpeedOutOfRange;
    if (std::abs(s.joints.tau[i]) > 2.0 * L.tau_max[j]) return SafeReason::kTorqueOutOfRange;
  }
  // Tilt: the body z axis in the world; cos(tilt) = R(2,2).
  const Mat3 R = s.imu.orientation.normalized().toRotationMatrix();
  if (R(2, 2) < std::cos(J.max_tilt)) return SafeReason::kTilt;
  return SafeReason::kNone;
}

void dampingCommand(ActuatorCommand& out) {
  for (auto& c : out.joint) {
    c.q_ref = 0.0;
    c.qd_ref = 0.0;
    c.kp = 0.0;
    c.kd = config::kJump.safe_kd;
    c.tau_ff = 0.0;
  }
}

bool clampCommand(ActuatorCommand& cmd) {
  const auto& P = config::kProtocol;
  const auto& L = config::kRobot.limits;
  for (const auto& c : cmd.joint)
    if (!std::isfinite(c.q_ref) || !std::isfinite(c.qd_ref) || !std::isfinite(c.kp) || !std::isfinite(c.kd) ||
        !std::isfinite(c.tau_ff))
      return false;
  for (int i = 0; i < kNumJoints; ++i) {
    auto& c = cmd.joint[i];
    const double tmax = L.tau_max[i % kJointsPerLeg];
    c.tau_ff = std::clamp(c.tau_ff, -tmax, tmax);
    c.kp = std::clamp(c.kp, P.kp_min, P.kp_max);
    c.kd = std::clamp(c.kd, P.kd_min, P.kd_max);
    c.q_ref = std::clamp(c.q_ref, P.p_min, P.p_max);
    c.qd_ref = std::clamp(c.qd_ref, P.v_min, P.v_max);
  }
  return true;
}

}  // namespace omnileap::jump
