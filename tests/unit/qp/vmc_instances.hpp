// The VMC ground-reaction-force QP (n = 12, m = 20), built from its physical
// parameters as described in /work/shared/qpbench/README.md: 4 feet at
// perturbed nominal positions, random a_ref and wdot_ref, friction pyramid
// (mu = 0.5) and 5 <= fz <= 250. Also returns the constant c = N'QN so that
// J = objective + c >= 0 is the original tracking cost.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "control/qp/dense_qp.hpp"

namespace qptest {

struct VmcQp {
  omnileap::qp::QpProblem<12, 20> p;
  double c = 0;
};

// Nominal foot positions relative to the CoM (FR, FL, RR, RL).
constexpr double kVmcNominalFoot[4][3] = {
    {0.19, -0.11, -0.28}, {0.19, 0.11, -0.28}, {-0.19, -0.11, -0.28}, {-0.19, 0.11, -0.28}};

// The QP for given foot positions r (relative to the CoM), a_ref and wdot_ref.
inline VmcQp makeVmcQpFrom(const Eigen::Vector3d r_feet[4], const Eigen::Vector3d& a, const Eigen::Vector3d& wd) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double mass = 9.0, mu = 0.5;
  Eigen::Matrix<double, 6, 12> Mm = Eigen::Matrix<double, 6, 12>::Zero();
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d& r = r_feet[f];
    Eigen::Matrix3d S;
    S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    Mm.block<3, 3>(0, 3 * f).setIdentity();
    Mm.block<3, 3>(3, 3 * f) = S;
  }
  Eigen::Matrix<double, 6, 1> Nv;
  Nv << mass * a.x(), mass * a.y(), mass * (a.z() + 9.81), 0.07 * wd.x(), 0.26 * wd.y(), 0.242 * wd.z();
  Eigen::Matrix<double, 6, 1> q;
  q << 1, 1, 10, 20, 10, 25;
  Eigen::Matrix<double, 12, 1> w;
  for (int f = 0; f < 4; ++f) w.segment<3>(3 * f) << 5e-5, 50e-5, 2e-5;
  VmcQp v;
  v.p.H = 2.0 * (Mm.transpose() * q.asDiagonal() * Mm);
  v.p.H.diagonal() += 2.0 * w;
  v.p.H = 0.5 * (v.p.H + v.p.H.transpose()).eval();
  v.p.g = -2.0 * Mm.transpose() * q.asDiagonal() * Nv;
  v.c = Nv.dot(q.asDiagonal() * Nv);
  v.p.A.setZero();
  for (int f = 0; f < 4; ++f) {
    const int x = 3 * f, y = x + 1, z = x + 2, r0 = 5 * f;
    v.p.A(r0, x) = 1; v.p.A(r0, z) = -mu; v.p.lb(r0) = -inf; v.p.ub(r0) = 0;
    v.p.A(r0 + 1, x) = 1; v.p.A(r0 + 1, z) = mu; v.p.lb(r0 + 1) = 0; v.p.ub(r0 + 1) = inf;
    v.p.A(r0 + 2, y) = 1; v.p.A(r0 + 2, z) = -mu; v.p.lb(r0 + 2) = -inf; v.p.ub(r0 + 2) = 0;
    v.p.A(r0 + 3, y) = 1; v.p.A(r0 + 3, z) = mu; v.p.lb(r0 + 3) = 0; v.p.ub(r0 + 3) = inf;
    v.p.A(r0 + 4, z) = 1; v.p.lb(r0 + 4) = 5; v.p.ub(r0 + 4) = 250;
  }
  return v;
}

// A random instance: feet within 3 cm of nominal, a_ref in [-20, 20]^2 x [10, 40],
// wdot_ref in [-20, 20]^3 (the qpbench generator's ranges).
inline VmcQp makeVmcQp(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // The same expressions as before the split (argument evaluation order
  // included), so the random instances are unchanged.
  Eigen::Vector3d r[4];
  const auto& nom = kVmcNominalFoot;
  for (int f = 0; f < 4; ++f) {
    Eigen::Vector3d rf(nom[f][0] + 0.03 * U(rng), nom[f][1] + 0.03 * U(rng), nom[f][2] + 0.03 * U(rng));
    r[f] = rf;
  }
  const Eigen::Vector3d a(20 * U(rng), 20 * U(rng), 25 + 15 * U(rng));
  const Eigen::Vector3d wd(20 * U(rng), 20 * U(rng), 20 * U(rng));
  return makeVmcQpFrom(r, a, wd);
}

// A feasible point of every VMC instance (each foot: fx = fy = 0, fz = 5).
inline Eigen::VectorXd vmcFeasiblePoint() {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(12);
  for (int f = 0; f < 4; ++f) x0(3 * f + 2) = 5;
  return x0;
}

}  // namespace qptest
