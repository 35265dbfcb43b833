// Shared helpers of the wbc tests: robot states built by hand and the
// physics checks every case applies (recomputed from the model and the leg
// kinematics, never taken from the controller's own diagnostics alone).
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "control/dynamics/robot_model.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "control/wbc/landing_wbc.hpp"
#include "omnileap_config.hpp"

namespace omnileap::wbc::test {

inline constexpr double kMass = 8.912;  // 3.3 + 4 (0.54 + 0.634 + 0.064) + 12 * 0.055
inline constexpr double kG = 9.81;

inline Vec12 standPosture() {
  Vec12 q;
  for (int i = 0; i < kNumLegs; ++i)
    q.segment<3>(3 * i) = Vec3(config::kStandJoint[0], config::kStandJoint[1], config::kStandJoint[2]);
  return q;
}

// Standing on flat ground at zero attitude, zero velocity, four contacts,
// reference = the state itself.
inline WbcInput standingInput() {
  WbcInput in;
  in.state.orientation = Quat::Identity();
  in.state.position = Vec3(0.1, -0.2, 0.28);
  in.state.q = standPosture();
  in.state.qd.setZero();
  for (bool& c : in.contact) c = true;
  in.ref.p = in.state.position;
  in.ref.v.setZero();
  in.ref.yaw = 0.0;
  in.ref.q_posture = standPosture();
  return in;
}

inline void expectFinite(const WbcOutput& out) {
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCommand& c = out.cmd.joint[j];
    EXPECT_TRUE(std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) &&
                std::isfinite(c.kd) && std::isfinite(c.tau_ff))
        << "joint " << j;
  }
  EXPECT_TRUE(out.f_world.allFinite());
  EXPECT_TRUE(out.tau_ff.allFinite());
}

// Friction pyramid and normal bounds on stance feet, exact zero on the others.
inline void expectContactForces(const WbcOutput& out, const bool contact[kNumLegs],
                                const config::WbcParams& p = config::kWbc) {
  const double tol = 1e-9 * p.f_max;
  for (int i = 0; i < kNumLegs; ++i) {
    const Vec3 f = out.f_world.segment<3>(3 * i);
    if (contact[i]) {
      EXPECT_LE(std::abs(f.x()), p.mu * f.z() + tol) << "leg " << i;
      EXPECT_LE(std::abs(f.y()), p.mu * f.z() + tol) << "leg " << i;
      EXPECT_GE(f.z(), p.f_min - tol) << "leg " << i;
      EXPECT_LE(f.z(), p.f_max + tol) << "leg " << i;
    } else {
      EXPECT_EQ(f.x(), 0.0) << "leg " << i;
      EXPECT_EQ(f.y(), 0.0) << "leg " << i;
      EXPECT_EQ(f.z(), 0.0) << "leg " << i;
    }
  }
}

// The floating-base rows of H vdot + c = [0; tau] + sum J_i' f_i with the
// solved vdot and f, recomputed from the model; returns the residual norm
// divided by the size of the terms.
inline double floatingBaseResidual(const dyn::RobotModel& m, const dyn::RobotState& s, const WbcOutput& out) {
  dyn::MatV H;
  dyn::VecV c;
  m.massMatrix(s, H);
  m.biasForces(s, c);
  Vec6 lhs = H.topRows<6>() * out.vdot + c.head<6>();
  Vec6 rhs = Vec6::Zero();
  for (int i = 0; i < kNumLegs; ++i) {
    dyn::Mat3V J;
    m.footJacobian(s, i, J);
    rhs += J.leftCols<6>().transpose() * out.f_world.segment<3>(3 * i);
  }
  const double scale = std::max(1.0, c.head<6>().norm() + rhs.norm());
  return (lhs - rhs).norm() / scale;
}

// Foot acceleration J_i vdot + Jdot_i v of leg i (world frame).
inline Vec3 footAcceleration(const dyn::RobotModel& m, const dyn::RobotState& s, int leg, const dyn::VecV& vdot) {
  dyn::Mat3V J;
  m.footJacobian(s, leg, J);
  return J * vdot + m.footBiasAcceleration(s, leg);
}

}  // namespace omnileap::wbc::test
