// 10,000 random QPs with a known optimum (see random_instances.hpp) at four
// sizes: the solver must return "optimal", a point that satisfies the KKT
// conditions to 1e-8 (scale-aware) and the constructed optimum x*.
// GCC 12 reports a false "may be used uninitialized" inside its own AVX-512
// intrinsics when Eigen's dynamic kernels are inlined (tests only).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <gtest/gtest.h>

#include <random>

#include "control/qp/dense_qp_sizes.hpp"
#include "tests/unit/qp/kkt_check.hpp"
#include "tests/unit/qp/random_instances.hpp"

using namespace omnileap::qp;

namespace {

template <int N, int M>
void runKnown(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  DenseQpSolver<N, M> solver;
  QpSolution<N, M> sol;
  double worst = 0, worst_x = 0;
  int max_iter = 0;
  for (int c = 0; c < count; ++c) {
    const auto k = qptest::makeKnownQp<N, M>(rng);
    Eigen::internal::set_is_malloc_allowed(false);
    const QpStatus st = solver.solve(k.p, sol);
    Eigen::internal::set_is_malloc_allowed(true);
    ASSERT_EQ(st, QpStatus::kOptimal) << "instance " << c;
    const auto r = qptest::kkt(k.p.H, k.p.g, k.p.A, k.p.lb, k.p.ub, sol.x, sol.y);
    ASSERT_LE(r.worst(), 1e-8) << "instance " << c << ": " << r.str();
    // x* is unique; its error is bounded by cond(H) times the residual, so
    // compare in the H-norm relative to the size of the problem's terms.
    const Eigen::Matrix<double, N, 1> e = sol.x - k.x_star;
    const double rel = std::sqrt(e.dot(k.p.H * e)) /
                       (std::sqrt(k.x_star.dot(k.p.H * k.x_star)) + k.p.g.norm() / std::sqrt(k.p.H.norm()) + 1e-300);
    ASSERT_LE(rel, 1e-7) << "instance " << c;
    worst = std::max(worst, r.worst());
    worst_x = std::max(worst_x, rel);
    max_iter = std::max(max_iter, sol.iterations);
  }
  std::printf("  %dx%d: %d instances, worst KKT %.2e, worst |x-x*|_H rel %.2e, max iterations %d\n", N, M, count,
              worst, worst_x, max_iter);
}

}  // namespace

TEST(QpKnownOptimum, Size3x5) { runKnown<3, 5>(2500, 1); }
TEST(QpKnownOptimum, Size12x20) { runKnown<12, 20>(2500, 2); }
TEST(QpKnownOptimum, Size18x26) { runKnown<18, 26>(2500, 3); }
TEST(QpKnownOptimum, Size6x30MoreRowsThanVariables) { runKnown<6, 30>(2500, 4); }
