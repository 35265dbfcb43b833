// Bad input and bad output: what makes the controller go SAFE, and the
// damping command it sends there (zero torque, zero stiffness, small kd).
// Nothing non-finite ever leaves the controller.
#pragma once

#include "interface/command_limits.hpp"
#include "interface/robot_io.hpp"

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

// The controller's output bounds: every field inside the actuator protocol's
// range, |tau_ff| <= the joint's tau_max. (The firmware supervisor clamps
// again, tighter, with the same functions: firmware/safety/command_limiter.)
const CommandBounds& outputBounds();

// Zero torque, zero stiffness, damping kJump.safe_kd: the robot sags softly
// (omnileap::dampedCommand with outputBounds(); q_ref 0).
void dampingCommand(ActuatorCommand& out);

// Clamps a command into outputBounds() (omnileap::limitCommand). Returns
// false if any field was non-finite (that joint is then the damped joint;
// the controller goes SAFE and sends dampingCommand).
bool clampCommand(ActuatorCommand& cmd);

}  // namespace omnileap::jump
