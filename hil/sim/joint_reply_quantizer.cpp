#include "hil/sim/joint_reply_quantizer.hpp"

namespace omnileap::hil {

JointReplyQuantizer::JointReplyQuantizer(const config::CanMap& map, const config::ActuatorProtocol& proto)
    : map_(map, proto) {}

void JointReplyQuantizer::apply(JointSensors& js) const {
  const config::ActuatorProtocol& pr = map_.protocol();
  for (int j = 0; j < kNumJoints; ++j) {
    const config::JointCanMap& m = map_.joint(j);
    // Joint -> motor space: the inverse of ActuatorBusMap::toJoint.
    actuator::MotorReply r;
    r.motor_id = uint8_t(m.motor_id);
    r.position = m.direction * (js.q[j] - m.offset) * m.extra_ratio;
    r.velocity = m.direction * js.qd[j] * m.extra_ratio;
    r.torque = m.direction * js.tau[j] / m.extra_ratio;
    can::CanFrame f;
    actuator::encodeReply(r, pr, false, f);
    actuator::MotorReply back;
    actuator::decodeReply(f, pr, back);
    map_.toJoint(j, back, js.q[j], js.qd[j], js.tau[j]);
  }
}

double JointReplyQuantizer::positionStep(int joint) const {
  const config::ActuatorProtocol& pr = map_.protocol();
  return actuator::quantStep(pr.p_min, pr.p_max, actuator::kPosBits) / map_.joint(joint).extra_ratio;
}

double JointReplyQuantizer::velocityStep(int joint) const {
  const config::ActuatorProtocol& pr = map_.protocol();
  return actuator::quantStep(pr.v_min, pr.v_max, actuator::kVelBits) / map_.joint(joint).extra_ratio;
}

double JointReplyQuantizer::torqueStep(int joint) const {
  const config::ActuatorProtocol& pr = map_.protocol();
  return actuator::quantStep(pr.t_min, pr.t_max, actuator::kTorqueBits) * map_.joint(joint).extra_ratio;
}

}  // namespace omnileap::hil
