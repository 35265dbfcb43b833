// What crosses the boundary between the controller and the robot, once per
// 1 ms tick: the sensor data the firmware decodes from CAN, and the actuator
// command it encodes back onto CAN. The built-in model (hil/), the C
// interface for other simulators and the firmware all use exactly these.
//
// Joint index j = 3 * leg + {0 abad, 1 hip, 2 knee}; legs FR, FL, RR, RL.
// Joint zero: leg straight down, foot below the abad joint's lateral offset.
// Signs: abad about +x of the body; hip and knee about -y of the body, so a
// positive hip angle swings the foot forward and a positive knee angle folds
// the lower leg forward (standing: abad 0, hip -0.8, knee 1.6 rad), as in
// Cheetah-Software.
#pragma once

#include <cstdint>

#include "interface/types.hpp"

namespace omnileap {

struct JointSensors {
  Vec12 q = Vec12::Zero();     // rad
  Vec12 qd = Vec12::Zero();    // rad/s
  Vec12 tau = Vec12::Zero();   // N m, as measured by the actuator
};

// IMU in the body frame. orientation rotates body vectors into the world
// frame (v_world = orientation * v_body). accel is the specific force
// (what an accelerometer reads: a - g, so +9.81 on z at rest).
struct ImuSample {
  Quat orientation = Quat::Identity();
  Vec3 gyro = Vec3::Zero();    // rad/s, body frame
  Vec3 accel = Vec3::Zero();   // m/s^2, body frame
  uint32_t sequence = 0;
};

struct SensorData {
  double time = 0.0;           // s, monotonic, from the firmware's clock
  JointSensors joints;
  ImuSample imu;
};

// One motor controller command (Ben Katz protocol): the motor runs
// tau = kp (q_ref - q) + kd (qd_ref - qd) + tau_ff at its own rate.
struct JointCommand {
  double q_ref = 0.0;
  double qd_ref = 0.0;
  double kp = 0.0;
  double kd = 0.0;
  double tau_ff = 0.0;
};

struct ActuatorCommand {
  JointCommand joint[kNumJoints];
};

}  // namespace omnileap
