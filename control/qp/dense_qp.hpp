// Dense fixed-size convex QP solver:
//
//   minimize 1/2 x'Hx + g'x   subject to   lb <= A x <= ub
//
// Goldfarb-Idnani dual active-set method (the method of QuadProg++ /
// eiquadprog), written for fixed sizes: no heap, no exceptions, bounded
// iterations. A two-sided row is one row whose active side carries a sign
// (never two one-sided rows), rows lb == ub are equalities; an optional warm
// start takes the previous answer's active set. See control/qp/README.md for
// the method and its figures.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

namespace omnileap::qp {

enum class QpStatus : uint8_t { kOptimal = 0, kInfeasible, kIterationLimit, kBadInput };

inline const char* toString(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration_limit";
    case QpStatus::kBadInput: return "bad_input";
  }
  return "unknown";
}

template <int N, int M>
struct QpProblem {
  Eigen::Matrix<double, N, N> H;       // symmetric positive definite (the lower triangle is read)
  Eigen::Matrix<double, N, 1> g;
  Eigen::Matrix<double, M, N> A;
  Eigen::Matrix<double, M, 1> lb, ub;  // +-inf allowed; lb == ub is an equality
};

template <int N, int M>
struct QpSolution {
  QpStatus status = QpStatus::kBadInput;
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();  // always finite
  // H x + g + A' y = 0; y_i > 0 only at the upper bound, y_i < 0 only at the lower.
  Eigen::Matrix<double, M, 1> y = Eigen::Matrix<double, M, 1>::Zero();
  double objective = 0;  // 1/2 x'Hx + g'x
  int iterations = 0;    // active-set changes (additions + removals)
};

}  // namespace omnileap::qp

#include "control/qp/dense_qp_solver.hpp"
