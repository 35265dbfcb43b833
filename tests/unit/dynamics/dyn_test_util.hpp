// Shared helpers of the dynamics tests: random states and an exact base
// motion under a constant body twist (independent of the model's code).
#pragma once

#include <cmath>
#include <random>

#include "control/dynamics/robot_model.hpp"

namespace dyntest {

using namespace omnileap;

inline dyn::RobotState randomState(std::mt19937& rng, double vel_scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dyn::RobotState s;
  s.orientation = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
  s.position = Vec3(u(rng), u(rng), 0.3 + 0.2 * u(rng));
  s.omega_body = vel_scale * 2.0 * Vec3(u(rng), u(rng), u(rng));
  s.v_body = vel_scale * Vec3(u(rng), u(rng), u(rng));
  for (int leg = 0; leg < 4; ++leg) {
    s.q[3 * leg + 0] = 0.5 * u(rng);
    s.q[3 * leg + 1] = -0.8 + 1.0 * u(rng);
    s.q[3 * leg + 2] = 1.6 + 0.8 * u(rng);
  }
  for (int j = 0; j < 12; ++j) s.qd[j] = vel_scale * 5.0 * u(rng);
  return s;
}

inline dyn::VecV velocityOf(const dyn::RobotState& s) {
  dyn::VecV v;
  v << s.omega_body, s.v_body, s.qd;
  return v;
}

// SO(3) exponential of a rotation vector, by Rodrigues' formula.
inline Mat3 expSO3(const Vec3& w) {
  const double th = w.norm();
  const Mat3 K = skew(w);
  if (th < 1e-9) return Mat3::Identity() + K + 0.5 * K * K;
  return Mat3::Identity() + std::sin(th) / th * K + (1.0 - std::cos(th)) / (th * th) * K * K;
}

// The state after time t when the body twist (omega_body, v_body) and qd are
// held constant (vdot = 0): R(t) = R0 exp(w t), p(t) = p0 + R0 V(w t) v t,
// q(t) = q0 + qd t. Exact, so finite differences along it only carry their
// own truncation error.
inline dyn::RobotState constantTwistState(const dyn::RobotState& s0, double t) {
  dyn::RobotState s = s0;
  const Vec3 phi = s0.omega_body * t;
  const double th = phi.norm();
  const Mat3 K = skew(phi);
  Mat3 V = Mat3::Identity() + 0.5 * K + K * K / 6.0;
  if (th > 1e-6) V = Mat3::Identity() + (1.0 - std::cos(th)) / (th * th) * K + (th - std::sin(th)) / (th * th * th) * K * K;
  const Mat3 R0 = s0.orientation.toRotationMatrix();
  s.orientation = Quat(R0 * expSO3(phi));
  s.position = s0.position + R0 * V * s0.v_body * t;
  s.q = s0.q + s0.qd * t;
  return s;
}

// Textbook spatial cross products as 6x6 matrices (Featherstone's crm,
// crf), for the reference algorithms the tests compare against: v x m =
// crm(v) m for motions, v x* f = crf(v) f = -crm(v)^T f for forces.
inline Mat6 crm(const Vec6& v) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = skew(v.head<3>());
  X.bottomRightCorner<3, 3>() = skew(v.head<3>());
  X.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
  return X;
}
inline Mat6 crf(const Vec6& v) { return -crm(v).transpose(); }

}  // namespace dyntest
