// Joint space <-> motor space on the CAN buses, from config::CanMap:
//   joint = direction * motor / extra_ratio + offset          (position)
//   qd    = direction * motor_velocity / extra_ratio
//   tau   = direction * motor_torque * extra_ratio              (power is conserved)
// so a joint command (q_ref, qd_ref, kp, kd, tau_ff) becomes the motor
// command (direction * (q_ref - offset) * r, direction * qd_ref * r,
// kp / r^2, kd / r^2, direction * tau_ff / r), which makes the motor's
// impedance law produce exactly the joint-space torque.
#pragma once

#include <cstdint>

#include "drivers/actuator/actuator_protocol.hpp"

namespace omnileap::actuator {

using config::CanMap;
using config::JointCanMap;
using config::kNumCanBuses;

// A frame and the bus it goes out on / came in from.
struct BusFrame {
  int bus = 0;
  can::CanFrame frame;
};

struct EncodeReport {
  int clamped = 0;      // joints whose command was clamped to the protocol range
  int non_finite = 0;   // joints whose command was NaN/Inf and sent as zero torque
  int avoided_special = 0;
};

// Why a CanMap is unusable (kMapOk when it is fine).
enum class MapError : uint8_t {
  kMapOk = 0,
  kBusOutOfRange,
  kMotorIdOutOfRange,  // > 0x7FF or equal to the master ID
  kDuplicateMotor,     // two joints with the same bus and motor ID
  kBadDirection,       // not +1 or -1
  kBadRatio,           // extra_ratio not finite and > 0
  kBadOffset,          // not finite
};
const char* mapErrorName(MapError e);

class ActuatorBusMap {
 public:
  ActuatorBusMap(const CanMap& map, const ActuatorProtocol& proto);

  // kMapOk when the map can be used; check it once at start-up.
  MapError validate() const { return error_; }
  int errorJoint() const { return error_joint_; }

  // Joint-space command of one joint -> its motor-space command.
  JointCommand toMotor(int joint, const JointCommand& c) const;
  // Inverse of toMotor (log decoders, the HIL model's motor side).
  JointCommand toJointCommand(int joint, const JointCommand& motor) const;
  // Motor reply -> joint-space q, qd, tau of that joint.
  void toJoint(int joint, const MotorReply& r, double& q, double& qd, double& tau) const;

  // All 12 command frames of one tick, frames[j] for joint j (tagged with its bus).
  EncodeReport encode(const ActuatorCommand& cmd, BusFrame (&frames)[kNumJoints]) const;
  // The same special frame (enter/exit motor mode, set zero) for every motor.
  void encodeSpecialAll(SpecialCommand c, BusFrame (&frames)[kNumJoints]) const;

  // A frame received on `bus`: if it is a reply from a mapped motor, writes
  // that joint's q, qd, tau into `out` and its index into *joint_out.
  DecodeStatus decode(int bus, const can::CanFrame& f, JointSensors& out, int* joint_out = nullptr) const;

  // Joint index of (bus, motor ID), -1 if none.
  int jointOf(int bus, unsigned motor_id) const;

  const JointCanMap& joint(int j) const { return map_.joint[j]; }
  const ActuatorProtocol& protocol() const { return proto_; }

 private:
  CanMap map_;
  ActuatorProtocol proto_;
  MapError error_ = MapError::kMapOk;
  int error_joint_ = -1;
};

// "FR_abad" ... "RL_knee".
const char* jointName(int joint);

}  // namespace omnileap::actuator
