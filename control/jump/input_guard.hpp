// Bad input and bad output: what makes the controller go SAFE, and the
// damping command it sends there (zero torque, zero stiffness, small kd).
// Nothing non-finite ever leaves the controller.
#pragma once

#include "control/common/robot_io.hpp"

namespace omnileap::jump {

enum class SafeReason : uint8_t {
  kNone = 0,
  kNonFiniteSensor,     // NaN/Inf in joints or IMU
  kBadQuaternion,       // IMU quaternion far from unit norm
  kGyroOutOfRange,
  kAccelOutOfRange,     // beyond the IMU's plausible range
  kTorqueOutOfRange,    // measured joint torque far beyond what the motor can give
  kJointOutOfRange,     // joint angle beyond the configured range + margin
  kJointSpeedOutOfRange,
  kTilt,                // roll or pitch beyond the configured limit
  kBadOutput,           // the control law produced a non-finite command
};
const char* toString(SafeReason r);

// Checks one tick's sensor data; kNone when it is usable.
SafeReason checkSensors(const SensorData& s);

// Zero torque, zero stiffness, damping safe_kd: the robot sags softly.
void dampingCommand(ActuatorCommand& out);

// Clamps a command into the configured limits (|tau_ff| <= tau_max, gains
// non-negative and within the protocol's range). Returns false (and leaves
// the command untouched) if any field is non-finite.
bool clampCommand(ActuatorCommand& cmd);

}  // namespace omnileap::jump
