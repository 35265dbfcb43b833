// Random Table I-like states for the VMC tests, and independent (dense,
// straight-from-the-formula) versions of what the controller builds.
#pragma once

#include <cmath>
#include <random>

#include "interface/types.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "control/vmc/virtual_model_controller.hpp"

namespace vmc_test {

using namespace omnileap;
using Mat12x20T = Eigen::Matrix<double, 20, 12>;

inline Mat3 expSo3(const Vec3& theta) {
  const double a = theta.norm();
  if (a < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(a, theta / a).toRotationMatrix();
}

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(uint64_t seed) : gen(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
  Vec3 vec(double lo, double hi) { return Vec3(uni(lo, hi), uni(lo, hi), uni(lo, hi)); }
  // A rotation of angle <= max_angle about a random axis.
  Mat3 rotation(double max_angle) {
    Vec3 axis = vec(-1, 1);
    while (axis.norm() < 1e-3) axis = vec(-1, 1);
    return expSo3(axis.normalized() * uni(0.0, max_angle));
  }
  bool coin(double p_true) { return uni(0, 1) < p_true; }
};

// Feet around the stance posture (0, -0.8, 1.6), attitude within +-15 deg,
// references a few cm / deg / tenths of m/s away: desired accelerations of
// the size Table I allows (+-20 m/s^2 horizontal, up to ~40 vertical).
inline vmc::VmcInput randomInput(Rng& r, double contact_probability = 1.0) {
  vmc::VmcInput in;
  const double deg = M_PI / 180.0;
  in.body.R = r.rotation(15 * deg);
  in.body.p = Vec3(r.uni(-0.2, 0.2), r.uni(-0.2, 0.2), r.uni(0.15, 0.32));
  in.body.v = r.vec(-0.5, 0.5);
  in.body.v.z() = r.uni(-0.5, 2.5);
  in.body.omega_body = r.vec(-1.0, 1.0);
  in.ref.p = in.body.p + Vec3(r.uni(-0.015, 0.015), r.uni(-0.015, 0.015), r.uni(0.0, 0.025));
  in.ref.v = in.body.v + r.vec(-0.3, 0.3);
  in.ref.R = in.body.R * r.rotation(4 * deg);
  in.ref.omega_body = r.vec(-0.5, 0.5);
  for (int leg = 0; leg < 4; ++leg) {
    in.q[3 * leg + 0] = r.uni(-0.2, 0.2);
    in.q[3 * leg + 1] = -0.8 + r.uni(-0.3, 0.3);
    in.q[3 * leg + 2] = 1.6 + r.uni(-0.4, 0.4);
    for (int j = 0; j < 3; ++j) in.qd[3 * leg + j] = r.uni(-3.0, 3.0);
    in.contact[leg] = r.coin(contact_probability);
  }
  return in;
}

inline Vec3 legQ(const Vec12& q, int leg) { return q.segment<3>(3 * leg); }

// Foot minus body origin in world axes, from the kinematics module.
inline void feetWorld(const Mat3& R, const Vec12& q, Vec3 r[4]) {
  for (int i = 0; i < 4; ++i) r[i] = R * kin::footInBody(i, legQ(q, i));
}

// The moment arms the controller balances about: feet from the robot's CoM
// (config::kVmcExtra.com_offset_body in the body frame), world axes.
inline void feetFromComWorld(const Mat3& R, const Vec12& q, Vec3 r[4]) {
  const auto& c = config::kVmcExtra.com_offset_body;
  for (int i = 0; i < 4; ++i) r[i] = R * (kin::footInBody(i, legQ(q, i)) - Vec3(c[0], c[1], c[2]));
}

// Dense M (6x12) straight from its definition.
inline Eigen::Matrix<double, 6, 12> denseM(const Vec3 r[4]) {
  Eigen::Matrix<double, 6, 12> M = Eigen::Matrix<double, 6, 12>::Zero();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      M(k, 3 * i + k) = 1.0;
      Vec3 e = Vec3::Zero();
      e[k] = 1.0;
      M.block<3, 1>(3, 3 * i + k) = r[i].cross(e);  // column k of [r]x
    }
  return M;
}

// tau = T f with T = blockdiag_i(-J_i^T R^T) (12x12).
inline Mat12 torqueMap(const Mat3& R, const Vec12& q) {
  Mat12 T = Mat12::Zero();
  for (int i = 0; i < 4; ++i)
    T.block<3, 3>(3 * i, 3 * i) = -kin::footJacobian(i, legQ(q, i)).transpose() * R.transpose();
  return T;
}

inline Mat12 torqueWeight(const config::VmcParams& v) {
  Mat12 W = Mat12::Zero();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) W(3 * i + k, 3 * i + k) = v.R_diag[k];
  return W;
}

inline Mat6 wrenchWeight(const config::VmcParams& v) {
  Mat6 Q = Mat6::Zero();
  for (int k = 0; k < 6; ++k) Q(k, k) = v.Q_diag[k];
  return Q;
}

// The paper's cost (M f - N)' Q (M f - N) + tau' Rw tau, evaluated directly.
inline double vmcCost(const Vec3 r[4], const Mat3& R, const Vec12& q, const Vec6& N, const Vec12& f,
                      const config::VmcParams& v = config::kVmc) {
  const Vec6 e = denseM(r) * f - N;
  const Vec12 tau = torqueMap(R, q) * f;
  return e.dot(wrenchWeight(v) * e) + tau.dot(torqueWeight(v) * tau);
}

// Max violation of the 20 rows, written out row by row from the spec.
inline double rowViolation(const Vec12& f, const bool contact[4], const config::VmcParams& v = config::kVmc) {
  double worst = 0;
  for (int i = 0; i < 4; ++i) {
    const double fx = f[3 * i], fy = f[3 * i + 1], fz = f[3 * i + 2];
    const double lo = contact[i] ? v.f_min : 0.0, hi = contact[i] ? v.f_max : 0.0;
    const double viol[6] = {fx - v.mu * fz, -(fx + v.mu * fz), fy - v.mu * fz, -(fy + v.mu * fz),
                            lo - fz, fz - hi};
    for (double x : viol) worst = std::max(worst, x);
  }
  return worst;
}

}  // namespace vmc_test
