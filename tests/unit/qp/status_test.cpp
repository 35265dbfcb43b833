// Statuses other than "optimal": infeasible problems, malformed input and the
// iteration limit, each on a problem whose answer is clear by hand.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "control/qp/dense_qp.hpp"

using namespace omnileap::qp;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::numeric_limits<double>::quiet_NaN();

// min 1/2 |x|^2 - (1,1)'x with x1 <= 0.5 and x1 + x2 in [-10, 10].
QpProblem<2, 2> base() {
  QpProblem<2, 2> p;
  p.H.setIdentity();
  p.g << -1, -1;
  p.A << 1, 0, 1, 1;
  p.lb << -kInf, -10;
  p.ub << 0.5, 10;
  return p;
}

QpStatus solveIt(const QpProblem<2, 2>& p, QpSolution<2, 2>& s) {
  DenseQpSolver<2, 2> solver;
  return solver.solve(p, s);
}
}  // namespace

TEST(QpStatus, Names) {
  EXPECT_STREQ(toString(QpStatus::kOptimal), "optimal");
  EXPECT_STREQ(toString(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(toString(QpStatus::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(toString(QpStatus::kBadInput), "bad_input");
}

TEST(QpStatus, BaseIsOptimal) {
  QpSolution<2, 2> s;
  ASSERT_EQ(solveIt(base(), s), QpStatus::kOptimal);
  EXPECT_NEAR(s.x(0), 0.5, 1e-15);  // x1 clipped, x2 free at 1
  EXPECT_NEAR(s.x(1), 1.0, 1e-15);
  EXPECT_NEAR(s.y(0), 0.5, 1e-15);  // 0.5 - 1 + y = 0
}

TEST(QpStatus, ContradictoryRowsAreInfeasible) {
  auto p = base();
  p.A << 1, 0, 1, 0;  // x1 <= 0.5 and x1 in [1, 2]
  p.lb << -kInf, 1;
  p.ub << 0.5, 2;
  QpSolution<2, 2> s;
  EXPECT_EQ(solveIt(p, s), QpStatus::kInfeasible);
  EXPECT_TRUE(s.x.isZero());
}

TEST(QpStatus, ContradictoryCombinationIsInfeasible) {
  // x1 <= 0.5, x2 <= 0.5 but x1 + x2 >= 3 (three rows, none contradicts alone).
  QpProblem<2, 3> p;
  p.H.setIdentity();
  p.g.setZero();
  p.A << 1, 0, 0, 1, 1, 1;
  p.lb << -kInf, -kInf, 3;
  p.ub << 0.5, 0.5, kInf;
  DenseQpSolver<2, 3> solver;
  QpSolution<2, 3> s;
  EXPECT_EQ(solver.solve(p, s), QpStatus::kInfeasible);
}

TEST(QpStatus, ContradictoryEqualitiesAreInfeasible) {
  auto p = base();
  p.A << 1, 1, 2, 2;  // x1 + x2 = 1 and 2 x1 + 2 x2 = 3
  p.lb << 1, 3;
  p.ub << 1, 3;
  QpSolution<2, 2> s;
  EXPECT_EQ(solveIt(p, s), QpStatus::kInfeasible);
}

TEST(QpStatus, RedundantEqualitiesAreFine) {
  auto p = base();
  p.A << 1, 1, 2, 2;  // x1 + x2 = 1 twice: x = (0.5, 0.5)
  p.lb << 1, 2;
  p.ub << 1, 2;
  QpSolution<2, 2> s;
  ASSERT_EQ(solveIt(p, s), QpStatus::kOptimal);
  EXPECT_NEAR(s.x(0), 0.5, 1e-14);
  EXPECT_NEAR(s.x(1), 0.5, 1e-14);
  // x + g + A'y = 0: 0.5 - 1 + y1 + 2 y2 = 0 in both components.
  EXPECT_NEAR(s.y(0) + 2 * s.y(1), 0.5, 1e-14);
}

TEST(QpStatus, UnsatisfiableInfiniteBoundIsInfeasible) {
  auto p = base();
  p.lb(1) = kInf;
  p.ub(1) = kInf;
  QpSolution<2, 2> s;
  EXPECT_EQ(solveIt(p, s), QpStatus::kInfeasible);
}

TEST(QpStatus, ZeroRowOutsideItsBoundsIsInfeasible) {
  auto p = base();
  p.A.row(1).setZero();  // 0 in [1, 2]
  p.lb(1) = 1;
  p.ub(1) = 2;
  QpSolution<2, 2> s;
  EXPECT_EQ(solveIt(p, s), QpStatus::kInfeasible);
}

TEST(QpStatus, BadInputs) {
  struct Case { const char* what; void (*edit)(QpProblem<2, 2>&); };
  const Case cases[] = {
      {"NaN in H", [](QpProblem<2, 2>& p) { p.H(1, 0) = kNan; }},
      {"Inf in H", [](QpProblem<2, 2>& p) { p.H(0, 0) = kInf; }},
      {"NaN in g", [](QpProblem<2, 2>& p) { p.g(1) = kNan; }},
      {"Inf in g", [](QpProblem<2, 2>& p) { p.g(0) = -kInf; }},
      {"NaN in A", [](QpProblem<2, 2>& p) { p.A(1, 1) = kNan; }},
      {"Inf in A", [](QpProblem<2, 2>& p) { p.A(0, 1) = kInf; }},
      {"NaN lb", [](QpProblem<2, 2>& p) { p.lb(1) = kNan; }},
      {"NaN ub", [](QpProblem<2, 2>& p) { p.ub(0) = kNan; }},
      {"lb > ub", [](QpProblem<2, 2>& p) { p.lb(1) = 3; p.ub(1) = 2; }},
      {"H indefinite", [](QpProblem<2, 2>& p) { p.H << 1, 2, 2, 1; }},
      {"H singular", [](QpProblem<2, 2>& p) { p.H << 1, 1, 1, 1; }},
      {"H negative", [](QpProblem<2, 2>& p) { p.H = -p.H; }},
      {"H zero", [](QpProblem<2, 2>& p) { p.H.setZero(); }},
  };
  for (const auto& c : cases) {
    auto p = base();
    c.edit(p);
    QpSolution<2, 2> s;
    s.x.setConstant(7);
    EXPECT_EQ(solveIt(p, s), QpStatus::kBadInput) << c.what;
    EXPECT_TRUE(s.x.isZero()) << c.what;
    EXPECT_TRUE(s.y.isZero()) << c.what;
  }
}

TEST(QpStatus, IterationLimit) {
  // Unconstrained optimum (1,1,1) violates all three rows x_i <= 0: it takes
  // three additions, so a limit of 2 must stop early, and 3 must suffice.
  QpProblem<3, 3> p;
  p.H.setIdentity();
  p.g.setConstant(-1);
  p.A.setIdentity();
  p.lb.setConstant(-kInf);
  p.ub.setZero();
  DenseQpSolver<3, 3> solver;
  QpSolution<3, 3> s;
  solver.setMaxIterations(2);
  EXPECT_EQ(solver.solve(p, s), QpStatus::kIterationLimit);
  EXPECT_TRUE(s.x.allFinite());
  EXPECT_EQ(s.iterations, 2);
  solver.setMaxIterations(3);
  ASSERT_EQ(solver.solve(p, s), QpStatus::kOptimal);
  EXPECT_EQ(s.iterations, 3);
  EXPECT_TRUE(s.x.isZero(1e-15));
  EXPECT_TRUE(s.y.isApproxToConstant(1.0, 1e-15));
  // Limit 0: only problems solved by the unconstrained optimum succeed.
  solver.setMaxIterations(0);
  EXPECT_EQ(solver.solve(p, s), QpStatus::kIterationLimit);
  p.ub.setConstant(2);
  EXPECT_EQ(solver.solve(p, s), QpStatus::kOptimal);
}

TEST(QpStatus, DefaultIterationLimitIsGenerous) {
  DenseQpSolver<12, 20> solver;
  EXPECT_EQ(solver.maxIterations(), 3 * (12 + 20));
}
