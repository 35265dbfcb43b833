// Small QPs whose solutions are worked out by hand.
// GCC 12 reports a false "may be used uninitialized" inside its own AVX-512
// intrinsics when Eigen's dynamic kernels are inlined (tests only).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <gtest/gtest.h>

#include <limits>

#include "control/qp/dense_qp.hpp"
#include "tests/unit/qp/kkt_check.hpp"

using namespace omnileap::qp;
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

// min 1/2 x^2 - 3x s.t. x <= 1: x = 1, H x + g + y = 1 - 3 + y = 0 -> y = 2 (upper bound, > 0).
TEST(QpHand, OneDimUpperBound) {
  QpProblem<1, 1> p;
  p.H << 1;
  p.g << -3;
  p.A << 1;
  p.lb << -kInf;
  p.ub << 1;
  DenseQpSolver<1, 1> s;
  QpSolution<1, 1> sol;
  ASSERT_EQ(s.solve(p, sol), QpStatus::kOptimal);
  EXPECT_NEAR(sol.x(0), 1.0, 1e-15);
  EXPECT_NEAR(sol.y(0), 2.0, 1e-15);
  EXPECT_NEAR(sol.objective, 0.5 - 3.0, 1e-15);
}

// min 1/2 |x|^2 s.t. x1 + x2 >= 2 and x1 - x2 = 0 -> x = (1, 1);
// x + A'y = 0 with rows (1,1),(1,-1): y1 + y2 = -1, y1 - y2 = -1 -> y = (-1, 0).
TEST(QpHand, TwoDimLowerBoundAndEquality) {
  QpProblem<2, 2> p;
  p.H.setIdentity();
  p.g.setZero();
  p.A << 1, 1, 1, -1;
  p.lb << 2, 0;
  p.ub << kInf, 0;
  DenseQpSolver<2, 2> s;
  QpSolution<2, 2> sol;
  ASSERT_EQ(s.solve(p, sol), QpStatus::kOptimal);
  EXPECT_NEAR(sol.x(0), 1.0, 1e-14);
  EXPECT_NEAR(sol.x(1), 1.0, 1e-14);
  EXPECT_NEAR(sol.y(0), -1.0, 1e-14);
  EXPECT_NEAR(sol.y(1), 0.0, 1e-14);
  EXPECT_NEAR(sol.objective, 1.0, 1e-14);
}
