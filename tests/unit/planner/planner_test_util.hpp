// Shared pieces of the planner tests: random Table I requests and an
// independent dense reference (monomial boundary matrices, jerk Gram matrix,
// KKT solve) that does not use the planner's closed form.
#pragma once

// GCC 12 with -march=native (AVX-512) reports a false -Wmaybe-uninitialized
// inside Eigen's vectorised reductions of the dynamic-size KKT matrix.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <Eigen/Dense>
#include <random>

#include "control/planner/min_jerk_planner.hpp"
#include "control/planner/time_allocation.hpp"

namespace plan_test {

using omnileap::Vec3;
using omnileap::plan::MinJerkTrajectory;
using omnileap::plan::PlanRequest;
using omnileap::plan::SegmentTimes;

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A random start state near standing and a take-off state drawn from the
// Table I box (kTakeoff) relative to it: position offset, absolute velocity
// and acceleration.
inline PlanRequest randomTable1Request(std::mt19937_64& rng) {
  const auto& k = omnileap::config::kTakeoff;
  PlanRequest r;
  r.p0 = Vec3(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, 0.22, 0.32));
  r.v0 = Vec3(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.2, 0.2));
  r.a0 = Vec3(uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0));
  r.p_end = r.p0 + Vec3(uniform(rng, k.p_min.x, k.p_max.x), uniform(rng, k.p_min.y, k.p_max.y),
                        uniform(rng, k.p_min.z, k.p_max.z));
  r.v_end = Vec3(uniform(rng, k.v_min.x, k.v_max.x), uniform(rng, k.v_min.y, k.v_max.y),
                 uniform(rng, k.v_min.z, k.v_max.z));
  r.a_end = Vec3(uniform(rng, k.a_min.x, k.a_max.x), uniform(rng, k.a_min.y, k.a_max.y),
                 uniform(rng, k.a_min.z, k.a_max.z));
  return r;
}

// d^k/dtau^k of tau^i at tau.
inline double monomialDerivative(int i, int k, double tau) {
  if (k > i) return 0.0;
  double f = 1.0;
  for (int j = 0; j < k; ++j) f *= double(i - j);
  return f * std::pow(tau, i - k);
}

// Derivative k of a segment polynomial at tau.
inline double polyDerivative(const double c[6], int k, double tau) {
  double s = 0.0;
  for (int i = 0; i < 6; ++i) s += c[i] * monomialDerivative(i, k, tau);
  return s;
}

// Gram matrix of the jerk on [0, h]: Q_ij = int_0^h (tau^i)''' (tau^j)''' dtau.
inline Eigen::Matrix<double, 6, 6> jerkGram(double h) {
  Eigen::Matrix<double, 6, 6> q = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 3; i < 6; ++i)
    for (int j = 3; j < 6; ++j) {
      const double ci = double(i * (i - 1) * (i - 2));
      const double cj = double(j * (j - 1) * (j - 2));
      const int e = i + j - 5;
      q(i, j) = ci * cj * std::pow(h, e) / double(e);
    }
  return q;
}

// The boundary matrix M(h): rows p, v, a at tau = 0 then at tau = h.
inline Eigen::Matrix<double, 6, 6> boundaryMatrix(double h) {
  Eigen::Matrix<double, 6, 6> m;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 6; ++i) {
      m(k, i) = monomialDerivative(i, k, 0.0);
      m(3 + k, i) = monomialDerivative(i, k, h);
    }
  return m;
}

// Jerk cost of one axis as a function of its 12 knot values
// (p, v, a at T0..T3), computed densely through M^-1 and the Gram matrix.
inline double denseAxisCost(const SegmentTimes& t, const Eigen::Matrix<double, 12, 1>& knots) {
  double j = 0.0;
  for (int s = 0; s < 3; ++s) {
    const double h = t.T[s + 1] - t.T[s];
    const Eigen::Matrix<double, 6, 1> b = knots.segment<6>(3 * s);
    const Eigen::Matrix<double, 6, 1> c = boundaryMatrix(h).fullPivLu().solve(b);
    j += c.dot(jerkGram(h) * c);
  }
  return j;
}

// Knot values of one axis read off a trajectory (p, v, a at T0..T3).
inline Eigen::Matrix<double, 12, 1> knotsOf(const MinJerkTrajectory& tr, int axis) {
  Eigen::Matrix<double, 12, 1> k;
  for (int knot = 0; knot < 4; ++knot) {
    const int s = knot < 3 ? knot : 2;
    const double tau = knot < 3 ? 0.0 : tr.times.T[3] - tr.times.T[2];
    for (int d = 0; d < 3; ++d) k(3 * knot + d) = polyDerivative(tr.coeff[axis][s], d, tau);
  }
  return k;
}

// Reference solve of one axis: the equality-constrained QP over the 18
// coefficients (3 segments x 6), min c^T Q c subject to the start and end
// states, the interior knot positions p1, p2 (both sides) and continuity of
// v and a at T1 and T2, through its dense KKT system.
inline Eigen::VectorXd kktAxisSolve(const SegmentTimes& t, double p0, double v0, double a0, double p1, double p2,
                                    double p3, double v3, double a3) {
  const int n = 18, m = 14;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  double h[3];
  for (int s = 0; s < 3; ++s) {
    h[s] = t.T[s + 1] - t.T[s];
    Q.block<6, 6>(6 * s, 6 * s) = jerkGram(h[s]);
  }
  int row = 0;
  auto setRow = [&](int seg, int deriv, double tau, double coef) {
    for (int i = 0; i < 6; ++i) A(row, 6 * seg + i) += coef * monomialDerivative(i, deriv, tau);
  };
  const double start[3] = {p0, v0, a0};
  const double end[3] = {p3, v3, a3};
  for (int d = 0; d < 3; ++d) { setRow(0, d, 0.0, 1.0); b(row++) = start[d]; }
  for (int d = 0; d < 3; ++d) { setRow(2, d, h[2], 1.0); b(row++) = end[d]; }
  setRow(0, 0, h[0], 1.0); b(row++) = p1;
  setRow(1, 0, 0.0, 1.0); b(row++) = p1;
  setRow(1, 0, h[1], 1.0); b(row++) = p2;
  setRow(2, 0, 0.0, 1.0); b(row++) = p2;
  for (int knot = 0; knot < 2; ++knot)
    for (int d = 1; d < 3; ++d) {
      setRow(knot, d, h[knot], 1.0);
      setRow(knot + 1, d, 0.0, -1.0);
      b(row++) = 0.0;
    }
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
  kkt.topLeftCorner(n, n) = 2.0 * Q;
  kkt.topRightCorner(n, m) = A.transpose();
  kkt.bottomLeftCorner(m, n) = A;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
  rhs.tail(m) = b;
  return kkt.fullPivLu().solve(rhs).head(n);
}

}  // namespace plan_test
