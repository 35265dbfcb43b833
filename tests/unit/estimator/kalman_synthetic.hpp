// Synthetic sensor data of a known rigid-body motion for the Kalman
// estimator tests: feet fixed in the world, the body at a known pose and
// velocity. Joint angles come from the leg IK (the estimator uses FK), joint
// rates from a central difference of the IK, so the truth is built
// independently of the estimator's code path.
#pragma once

#include <gtest/gtest.h>

#include "interface/robot_io.hpp"
#include "control/kinematics/leg_kinematics.hpp"

namespace kf_test {

using namespace omnileap;

// Feet of the standing posture, on the ground, for a body at the origin.
inline void standingFeet(Vec3 feet[4]) {
  for (int leg = 0; leg < 4; ++leg) {
    const Vec3 q(config::kStandJoint[0], config::kStandJoint[1], config::kStandJoint[2]);
    feet[leg] = kin::footInBody(leg, q);
    feet[leg].z() = 0.0;
  }
}

inline Vec3 ikOrFail(int leg, const Vec3& foot_body) {
  Vec3 q;
  EXPECT_EQ(kin::inverseKinematics(leg, foot_body, q), kin::IkStatus::kOk);
  return q;
}

// Body at p with orientation R_wb, translating at v (no rotation), feet at
// feet_world moving at foot_vel_world (null: fixed); the IMU reads
// orientation, zero gyro and the specific force of a body acceleration
// a_world.
inline SensorData sensorsAt(const Vec3& p, const Vec3& v, const Quat& orientation, const Vec3 feet_world[4],
                            double t, const Vec3& a_world = Vec3::Zero(), const Vec3* foot_vel_world = nullptr) {
  SensorData s;
  s.time = t;
  const Mat3 R = orientation.toRotationMatrix();
  const double h = 1e-5;
  for (int leg = 0; leg < 4; ++leg) {
    const Vec3 fv = foot_vel_world ? foot_vel_world[leg] : Vec3::Zero();
    const Vec3 q = ikOrFail(leg, R.transpose() * (feet_world[leg] - p));
    const Vec3 qp = ikOrFail(leg, R.transpose() * (feet_world[leg] + fv * h - (p + v * h)));
    const Vec3 qm = ikOrFail(leg, R.transpose() * (feet_world[leg] - fv * h - (p - v * h)));
    s.joints.q.segment<3>(3 * leg) = q;
    s.joints.qd.segment<3>(3 * leg) = (qp - qm) / (2.0 * h);
  }
  s.imu.orientation = orientation;
  s.imu.accel = R.transpose() * (a_world - Vec3(0, 0, -config::kRobot.gravity));
  return s;
}

}  // namespace kf_test
