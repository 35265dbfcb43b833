// Random QPs with a known optimum, built backwards from the KKT conditions:
// pick x*, the rows' roles (active at lb / ub with a multiplier of the right
// sign or zero, equality, inactive, free), set the bounds from A x*, then
// g = -H x* - A' y*. Since H is positive definite, x* is the unique optimum.
// Degenerate structure on purpose: duplicated rows, parallel (scaled) rows,
// rows active with zero multiplier, more active rows than variables.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "control/qp/dense_qp_sizes.hpp"

namespace qptest {

template <int N, int M>
struct KnownQp {
  omnileap::qp::QpProblem<N, M> p;
  Eigen::Matrix<double, N, 1> x_star;
  Eigen::Matrix<double, M, 1> y_star;
};

template <int N, int M>
KnownQp<N, M> makeKnownQp(std::mt19937_64& rng) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
  KnownQp<N, M> k;
  // H = Q diag(eig) Q' with eigenvalues spread over up to 4 decades.
  // Dynamic-size QR (tests may allocate): a fixed-size HouseholderQR per
  // (N, M) instantiation cost ~15 s of compile time each.
  Eigen::MatrixXd G(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) G(i, j) = U(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  const Eigen::Matrix<double, N, N> Q = Eigen::MatrixXd(qr.householderQ());
  const double decades = 4.0 * P(rng);
  Eigen::Matrix<double, N, 1> eig;
  for (int i = 0; i < N; ++i) eig(i) = std::pow(10.0, -decades * P(rng));
  const double hscale = std::pow(10.0, 2.0 * U(rng));
  k.p.H = hscale * Q * eig.asDiagonal() * Q.transpose();
  k.p.H = 0.5 * (k.p.H + k.p.H.transpose()).eval();
  const double xs = std::pow(10.0, U(rng));
  for (int i = 0; i < N; ++i) k.x_star(i) = xs * U(rng);
  // Rows: sparse (1-3 nonzeros) or dense, each with a role.
  const double ys = hscale * xs;
  for (int i = 0; i < M; ++i) {
    const int kind = int(P(rng) * 10.0);
    k.p.A.row(i).setZero();
    if (i > 0 && kind == 0) {  // duplicate of an earlier row, same bounds
      const int j = int(P(rng) * i);
      k.p.A.row(i) = k.p.A.row(j);
      k.p.lb(i) = k.p.lb(j);
      k.p.ub(i) = k.p.ub(j);
      k.y_star(i) = 0;
      continue;
    }
    if (i > 0 && kind == 1) {  // parallel: a scaled copy (negative scale flips the sides)
      const int j = int(P(rng) * i);
      const double c = (P(rng) < 0.5 ? -1.0 : 1.0) * (0.5 + 2.0 * P(rng));
      k.p.A.row(i) = c * k.p.A.row(j);
      k.p.lb(i) = c > 0 ? c * k.p.lb(j) : c * k.p.ub(j);
      k.p.ub(i) = c > 0 ? c * k.p.ub(j) : c * k.p.lb(j);
      if (!(k.p.lb(i) <= k.p.ub(i))) { k.p.lb(i) = -inf; k.p.ub(i) = inf; }
      k.y_star(i) = 0;
      continue;
    }
    if (P(rng) < 0.6) {
      const int nz = 1 + int(P(rng) * 3.0);
      for (int t = 0; t < nz; ++t) k.p.A(i, int(P(rng) * N)) = U(rng) * 2.0;
    } else {
      for (int j = 0; j < N; ++j) k.p.A(i, j) = U(rng);
    }
    if (k.p.A.row(i).squaredNorm() == 0) k.p.A(i, int(P(rng) * N)) = 1.0;
    const double ax = k.p.A.row(i).dot(k.x_star);
    const double span = xs * (0.1 + P(rng));
    const double role = P(rng);
    k.y_star(i) = 0;
    if (role < 0.2) {         // active at lb, y < 0
      k.p.lb(i) = ax; k.p.ub(i) = P(rng) < 0.5 ? inf : ax + span; k.y_star(i) = -ys * P(rng);
    } else if (role < 0.4) {  // active at ub, y > 0
      k.p.ub(i) = ax; k.p.lb(i) = P(rng) < 0.5 ? -inf : ax - span; k.y_star(i) = ys * P(rng);
    } else if (role < 0.5) {  // active with zero multiplier
      k.p.lb(i) = ax; k.p.ub(i) = P(rng) < 0.5 ? inf : ax + span;
    } else if (role < 0.55) { // equality, multiplier of any sign
      k.p.lb(i) = k.p.ub(i) = ax; k.y_star(i) = ys * U(rng);
    } else if (role < 0.9) {  // inactive, one or two sided
      k.p.lb(i) = ax - span * (0.01 + P(rng)); k.p.ub(i) = P(rng) < 0.5 ? inf : ax + span * (0.01 + P(rng));
    } else {                  // free row
      k.p.lb(i) = -inf; k.p.ub(i) = inf;
    }
  }
  k.p.g = -k.p.H * k.x_star - k.p.A.transpose() * k.y_star;
  return k;
}

}  // namespace qptest
