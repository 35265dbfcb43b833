#include "control/flight/flight_controller.hpp"

#include <algorithm>

#include "control/kinematics/leg_kinematics.hpp"

namespace omnileap::flight {

Vec12 standingPosture() {
  Vec12 q;
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int j = 0; j < kJointsPerLeg; ++j) q[3 * leg + j] = config::kStandJoint[j];
  return q;
}

Vec3 raibertShift(const Vec3& v) {
  const auto& F = config::kFlight;
  Vec3 shift = Vec3::Zero();
  if (v.allFinite()) {
    shift.head<2>() = F.raibert_gain * v.head<2>();
    const double n = shift.norm();
    if (n > F.max_placement_shift) shift *= F.max_placement_shift / n;
  }
  return shift;
}

LandingPosture levelLandingPosture(const Mat3& R, double yaw, const Vec3& shift_world) {
  const auto& F = config::kFlight;
  LandingPosture out;
  const Mat3 Rz = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  Vec3 shift = Vec3::Zero();
  if (shift_world.allFinite()) shift.head<2>() = shift_world.head<2>();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const kin::LegParams lp = kin::legParams(leg);
    const Vec3 foot(lp.abad_location.x(), lp.abad_location.y() + lp.side * (lp.l1 + F.foot_width_extra),
                    -F.landing_height);
    out.foot_body[leg] = R.transpose() * (Rz * foot + shift);
    Vec3 q;
    if (kin::inverseKinematics(leg, out.foot_body[leg], q) != kin::IkStatus::kOk) out.reachable = false;
    out.q.segment<3>(3 * leg) = q;
  }
  return out;
}

LandingPosture landingPosture(const Vec3& v_body) {
  const auto& F = config::kFlight;
  LandingPosture out;
  const Vec3 shift = raibertShift(v_body);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const kin::LegParams lp = kin::legParams(leg);
    const Vec3 foot(lp.abad_location.x(), lp.abad_location.y() + lp.side * (lp.l1 + F.foot_width_extra),
                    -F.landing_height);
    out.foot_body[leg] = foot + shift;
    Vec3 q;
    if (kin::inverseKinematics(leg, out.foot_body[leg], q) != kin::IkStatus::kOk) out.reachable = false;
    out.q.segment<3>(3 * leg) = q;
  }
  return out;
}

void flightCommand(const LandingPosture& posture, ActuatorCommand& out) {
  const auto& F = config::kFlight;
  for (int j = 0; j < kNumJoints; ++j) {
    JointCommand& c = out.joint[j];
    c.q_ref = posture.q[j];
    c.qd_ref = 0.0;
    c.kp = F.kp[j % kJointsPerLeg];
    c.kd = F.kd[j % kJointsPerLeg];
    c.tau_ff = 0.0;
  }
}

}  // namespace omnileap::flight
