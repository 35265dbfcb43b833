#include "control/jump/input_guard.hpp"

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
  const auto& I = config::kImuLimits;  // shared with the firmware supervisor
  const auto& L = config::kRobot.limits;
  if (!std::isfinite(s.time) || !s.joints.q.allFinite() || !s.joints.qd.allFinite() ||
      !s.joints.tau.allFinite() || !s.imu.orientation.coeffs().allFinite() || !s.imu.gyro.allFinite() ||
      !s.imu.accel.allFinite())
    return SafeReason::kNonFiniteSensor;
  if (std::abs(s.imu.orientation.norm() - 1.0) > I.max_quat_norm_error) return SafeReason::kBadQuaternion;
  if (s.imu.gyro.cwiseAbs().maxCoeff() > I.max_gyro) return SafeReason::kGyroOutOfRange;
  if (s.imu.accel.cwiseAbs().maxCoeff() > I.max_accel) return SafeReason::kAccelOutOfRange;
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

namespace {
constexpr CommandBounds makeOutputBounds() {
  const auto& P = config::kProtocol;
  const auto& L = config::kRobot.limits;
  CommandBounds b{};
  for (int k = 0; k < kJointsPerLeg; ++k) {
    JointCommandBounds& r = b.joint[k];
    r.q_ref = FieldRange{P.p_min, P.p_max};
    r.qd_ref = FieldRange{P.v_min, P.v_max};
    r.kp = FieldRange{P.kp_min, P.kp_max};
    r.kd = FieldRange{P.kd_min, P.kd_max};
    r.tau_ff = FieldRange{-L.tau_max[k], L.tau_max[k]};
  }
  return b;
}
constexpr CommandBounds kOutputBounds = makeOutputBounds();
}  // namespace

const CommandBounds& outputBounds() { return kOutputBounds; }

void dampingCommand(ActuatorCommand& out) { dampedCommand(out, kOutputBounds, config::kJump.safe_kd); }

bool clampCommand(ActuatorCommand& cmd) { return limitCommand(cmd, kOutputBounds, config::kJump.safe_kd).non_finite == 0; }

}  // namespace omnileap::jump
