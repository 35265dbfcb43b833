#include "drivers/actuator/actuator_bus_map.hpp"

#include <cmath>

namespace omnileap::actuator {

const char* mapErrorName(MapError e) {
  switch (e) {
    case MapError::kMapOk: return "ok";
    case MapError::kBusOutOfRange: return "bus index out of range";
    case MapError::kMotorIdOutOfRange: return "motor ID above 0x7FF or equal to the master ID";
    case MapError::kDuplicateMotor: return "two joints share a bus and motor ID";
    case MapError::kBadDirection: return "direction is not +1 or -1";
    case MapError::kBadRatio: return "extra ratio is not a finite positive number";
    case MapError::kBadOffset: return "offset is not finite";
  }
  return "unknown map error";
}

ActuatorBusMap::ActuatorBusMap(const CanMap& map, const ActuatorProtocol& proto) : map_(map), proto_(proto) {
  for (int j = 0; j < kNumJoints && error_ == MapError::kMapOk; ++j) {
    const JointCanMap& m = map_.joint[j];
    MapError e = MapError::kMapOk;
    if (m.bus < 0 || m.bus >= kNumCanBuses) e = MapError::kBusOutOfRange;
    else if (m.motor_id > can::kStdIdMask || m.motor_id == proto_.master_id) e = MapError::kMotorIdOutOfRange;
    else if (m.direction != 1.0 && m.direction != -1.0) e = MapError::kBadDirection;
    else if (!(std::isfinite(m.extra_ratio) && m.extra_ratio > 0.0)) e = MapError::kBadRatio;
    else if (!std::isfinite(m.offset)) e = MapError::kBadOffset;
    for (int k = 0; k < j && e == MapError::kMapOk; ++k)
      if (map_.joint[k].bus == m.bus && map_.joint[k].motor_id == m.motor_id) e = MapError::kDuplicateMotor;
    if (e != MapError::kMapOk) {
      error_ = e;
      error_joint_ = j;
    }
  }
}

JointCommand ActuatorBusMap::toMotor(int joint, const JointCommand& c) const {
  const JointCanMap& m = map_.joint[joint];
  const double r = m.extra_ratio;
  JointCommand o;
  o.q_ref = m.direction * (c.q_ref - m.offset) * r;
  o.qd_ref = m.direction * c.qd_ref * r;
  o.kp = c.kp / (r * r);
  o.kd = c.kd / (r * r);
  o.tau_ff = m.direction * c.tau_ff / r;
  return o;
}

JointCommand ActuatorBusMap::toJointCommand(int joint, const JointCommand& c) const {
  const JointCanMap& m = map_.joint[joint];
  const double r = m.extra_ratio;
  JointCommand o;
  o.q_ref = m.direction * c.q_ref / r + m.offset;
  o.qd_ref = m.direction * c.qd_ref / r;
  o.kp = c.kp * r * r;
  o.kd = c.kd * r * r;
  o.tau_ff = m.direction * c.tau_ff * r;
  return o;
}

void ActuatorBusMap::toJoint(int joint, const MotorReply& rep, double& q, double& qd, double& tau) const {
  const JointCanMap& m = map_.joint[joint];
  q = m.direction * rep.position / m.extra_ratio + m.offset;
  qd = m.direction * rep.velocity / m.extra_ratio;
  tau = m.direction * rep.torque * m.extra_ratio;
}

EncodeReport ActuatorBusMap::encode(const ActuatorCommand& cmd, BusFrame (&frames)[kNumJoints]) const {
  EncodeReport rep;
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCanMap& m = map_.joint[j];
    frames[j].bus = m.bus;
    const uint8_t f = encodeCommand(toMotor(j, cmd.joint[j]), proto_, uint8_t(m.motor_id), frames[j].frame);
    // Motor IDs are 11-bit; encodeCommand takes the low 8 bits, so restore the full ID.
    frames[j].frame.id = m.motor_id;
    if (f & kEncodeClamped) ++rep.clamped;
    if (f & kEncodeNonFinite) ++rep.non_finite;
    if (f & kEncodeAvoidedSpecial) ++rep.avoided_special;
  }
  return rep;
}

void ActuatorBusMap::encodeSpecialAll(SpecialCommand c, BusFrame (&frames)[kNumJoints]) const {
  for (int j = 0; j < kNumJoints; ++j) {
    frames[j].bus = map_.joint[j].bus;
    encodeSpecial(c, 0, frames[j].frame);
    frames[j].frame.id = map_.joint[j].motor_id;
  }
}

int ActuatorBusMap::jointOf(int bus, unsigned motor_id) const {
  for (int j = 0; j < kNumJoints; ++j)
    if (map_.joint[j].bus == bus && map_.joint[j].motor_id == motor_id) return j;
  return -1;
}

DecodeStatus ActuatorBusMap::decode(int bus, const can::CanFrame& f, JointSensors& out, int* joint_out) const {
  MotorReply r;
  const DecodeStatus s = decodeReply(f, proto_, r);
  if (s != DecodeStatus::kOk) return s;
  const int j = jointOf(bus, r.motor_id);
  if (j < 0) return DecodeStatus::kUnknownMotor;
  double q = 0, qd = 0, tau = 0;
  toJoint(j, r, q, qd, tau);
  out.q[j] = q;
  out.qd[j] = qd;
  out.tau[j] = tau;
  if (joint_out) *joint_out = j;
  return DecodeStatus::kOk;
}

const char* jointName(int joint) {
  static const char* const kNames[kNumJoints] = {"FR_abad", "FR_hip", "FR_knee", "FL_abad", "FL_hip", "FL_knee",
                                                 "RR_abad", "RR_hip", "RR_knee", "RL_abad", "RL_hip", "RL_knee"};
  return (joint >= 0 && joint < kNumJoints) ? kNames[joint] : "?";
}

}  // namespace omnileap::actuator
