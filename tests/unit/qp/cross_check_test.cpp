// The solver against independent references: brute-force enumeration of all
// active sets on random 3x5 problems, and a long-double primal active-set
// method on VMC force-distribution instances.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <gtest/gtest.h>

#include <random>

#include "control/qp/dense_qp_sizes.hpp"
#include "tests/unit/qp/kkt_check.hpp"
#include "tests/unit/qp/reference_qp.hpp"
#include "tests/unit/qp/vmc_instances.hpp"

using namespace omnileap::qp;

TEST(QpCrossCheck, BruteForce3x5) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  constexpr double inf = std::numeric_limits<double>::infinity();
  DenseQpSolver<3, 5> solver;
  QpSolution<3, 5> sol;
  int infeasible = 0;
  for (int c = 0; c < 500; ++c) {
    QpProblem<3, 5> p;
    Eigen::Matrix3d B = Eigen::Matrix3d::NullaryExpr([&](Eigen::Index, Eigen::Index) { return U(rng); });
    p.H = B * B.transpose() + 0.05 * Eigen::Matrix3d::Identity();
    for (int j = 0; j < 3; ++j) p.g(j) = 3 * U(rng);
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 3; ++j) p.A(i, j) = U(rng);
      const double lo = U(rng), w = 1.5 * (U(rng) + 1);
      const double kind = U(rng);
      p.lb(i) = kind < -0.5 ? -inf : lo;
      p.ub(i) = kind > 0.5 ? inf : (kind > 0.4 ? p.lb(i) : lo + w);
      if (p.lb(i) == -inf && p.ub(i) == inf) p.ub(i) = lo + w;
    }
    const auto ref = qptest::bruteForce(p.H, p.g, p.A, p.lb, p.ub);
    const QpStatus st = solver.solve(p, sol);
    if (!ref.ok) {  // no feasible active set: the problem is infeasible
      EXPECT_EQ(st, QpStatus::kInfeasible) << "instance " << c;
      ++infeasible;
      continue;
    }
    ASSERT_EQ(st, QpStatus::kOptimal) << "instance " << c;
    EXPECT_NEAR(sol.objective, ref.objective, 1e-9 * (1 + std::fabs(ref.objective))) << "instance " << c;
    EXPECT_LE((sol.x - Eigen::Vector3d(ref.x)).norm(), 1e-7 * (1 + ref.x.norm())) << "instance " << c;
  }
  std::printf("  %d of 500 were infeasible\n", infeasible);
  EXPECT_GT(infeasible, 5);  // the generator must exercise both outcomes
  EXPECT_LT(infeasible, 400);
}

TEST(QpCrossCheck, VmcAgainstPrimalActiveSet) {
  qptest::VmcRandom rng(20240601);
  DenseQpSolver<12, 20> solver;
  QpSolution<12, 20> sol;
  double worst_f = 0, worst_j = 0;
  int max_iter = 0;
  for (int c = 0; c < 2000; ++c) {
    const auto v = qptest::makeVmcQp(rng);
    Eigen::internal::set_is_malloc_allowed(false);
    ASSERT_EQ(solver.solve(v.p, sol), QpStatus::kOptimal) << "instance " << c;
    Eigen::internal::set_is_malloc_allowed(true);
    const auto r = qptest::kkt(v.p.H, v.p.g, v.p.A, v.p.lb, v.p.ub, sol.x, sol.y);
    ASSERT_LE(r.worst(), 1e-8) << r.str();
    const auto ref = qptest::referenceSolve(v.p.H, v.p.g, v.p.A, v.p.lb, v.p.ub, qptest::vmcFeasiblePoint());
    ASSERT_TRUE(ref.ok);
    // Cost compared as J = objective + c (the tracking cost, >= 0): the bare
    // objective is ~ -1e6 and would hide differences.
    const double j_ref = ref.objective + v.c, j = sol.objective + v.c;
    const double rel = std::fabs(j - j_ref) / std::max(std::fabs(j_ref), 1e-6 * std::fabs(v.c));
    EXPECT_LE(rel, 1e-9) << "instance " << c << " J " << j << " ref " << j_ref;
    const double df = (sol.x - Eigen::Matrix<double, 12, 1>(ref.x)).cwiseAbs().maxCoeff();
    EXPECT_LE(df, 1e-6) << "instance " << c;
    worst_f = std::max(worst_f, df);
    worst_j = std::max(worst_j, rel);
    max_iter = std::max(max_iter, sol.iterations);
  }
  std::printf("  VMC: max |f - f_ref| %.2e N, max rel J diff %.2e, max iterations %d\n", worst_f, worst_j, max_iter);
}
