// The joint sensors as the controller gets them over CAN: each joint's q, qd
// and measured torque are mapped to motor space by the config's bus map,
// packed into the actuator's reply frame (16-bit position over +-12.5 rad,
// 12-bit velocity over +-65 rad/s, 12-bit torque over +-18 N m with the
// Mini Cheetah protocol: config::kProtocol) and decoded back exactly as the
// firmware decodes a reply. So the values carry the protocol's resolution
// and its range clamp (a knee torque beyond the torque field's range reads
// as the range end, as on the robot).
//
// The motor firmware TRUNCATES when it packs (drivers/actuator), so a decoded
// value lies within one step below the true value (mean -1/2 step): every
// decoded value is the lower end of the step that holds the true value, i.e.
// within half a step of that step's midpoint.
#pragma once

#include "drivers/actuator/actuator_bus_map.hpp"
#include "interface/robot_io.hpp"

namespace omnileap::hil {

class JointReplyQuantizer {
 public:
  explicit JointReplyQuantizer(const config::CanMap& map = config::kCanMap,
                               const config::ActuatorProtocol& proto = config::kProtocol);
  // q, qd, tau of every joint replaced by what one reply frame carries.
  void apply(JointSensors& j) const;
  // One step (LSB) of the position, velocity and torque fields in joint
  // space (motor step scaled by the joint's extra ratio).
  double positionStep(int joint) const;
  double velocityStep(int joint) const;
  double torqueStep(int joint) const;

 private:
  actuator::ActuatorBusMap map_;
};

}  // namespace omnileap::hil
