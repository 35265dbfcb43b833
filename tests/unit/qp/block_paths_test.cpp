// The solver has two code paths: N <= 24 runs the compile-time unrolled,
// 4-row-block factorisation and row scores; larger N the plain loops. Both
// must give the same optimum, and sizes that are not multiples of 4 (partial
// blocks, padding rows) must be exact too.
// GCC 12 reports a false "may be used uninitialized" inside its own AVX-512
// intrinsics when Eigen's dynamic kernels are inlined (tests only).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "control/qp/dense_qp_sizes.hpp"
#include "tests/unit/qp/kkt_check.hpp"
#include "tests/unit/qp/random_instances.hpp"

using namespace omnileap::qp;

namespace {

template <int N, int M>
void knownOptimum(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto solver = std::make_unique<DenseQpSolver<N, M>>();
  QpSolution<N, M> sol;
  for (int c = 0; c < count; ++c) {
    const auto k = qptest::makeKnownQp<N, M>(rng);
    ASSERT_EQ(solver->solve(k.p, sol), QpStatus::kOptimal) << "instance " << c;
    const auto r = qptest::kkt(k.p.H, k.p.g, k.p.A, k.p.lb, k.p.ub, sol.x, sol.y);
    ASSERT_LE(r.worst(), 1e-8) << "instance " << c << ": " << r.str();
  }
}

}  // namespace

// Partial blocks: N = 5 (blocks of 4 + 1), M = 3 and M = 7 (padding rows).
TEST(QpBlockPaths, PartialBlocksSmall) { knownOptimum<5, 3>(1000, 11); }
TEST(QpBlockPaths, PartialBlocksRows) { knownOptimum<7, 7>(1000, 12); }
// N = 26 > kUnrollMax: the loop path, with partial blocks in both N and M.
TEST(QpBlockPaths, LoopPath26x30) { knownOptimum<26, 30>(300, 13); }

// A 12x20 problem (unrolled path) embedded in a 26x20 one (loop path): the
// 14 extra variables have H = I, g = 0 and zero columns in A, so the optimum
// is the 12x20 one padded with zeros; both paths must agree to rounding (1e-8 of |x|).
TEST(QpBlockPaths, UnrolledAndLoopPathsAgree) {
  std::mt19937_64 rng(14);
  auto small = std::make_unique<DenseQpSolver<12, 20>>();
  auto big = std::make_unique<DenseQpSolver<26, 20>>();
  QpSolution<12, 20> s1;
  QpSolution<26, 20> s2;
  QpProblem<26, 20> P;
  for (int c = 0; c < 500; ++c) {
    const auto k = qptest::makeKnownQp<12, 20>(rng);
    P.H.setIdentity();
    P.H.topLeftCorner<12, 12>() = k.p.H;
    P.g.setZero();
    P.g.head<12>() = k.p.g;
    P.A.setZero();
    P.A.leftCols<12>() = k.p.A;
    P.lb = k.p.lb;
    P.ub = k.p.ub;
    ASSERT_EQ(small->solve(k.p, s1), QpStatus::kOptimal);
    ASSERT_EQ(big->solve(P, s2), QpStatus::kOptimal);
    const double scale = 1.0 + k.x_star.cwiseAbs().maxCoeff();
    EXPECT_LE((s2.x.head<12>() - s1.x).cwiseAbs().maxCoeff(), 1e-8 * scale) << "instance " << c;
    EXPECT_LE(s2.x.tail<14>().cwiseAbs().maxCoeff(), 1e-12 * scale) << "instance " << c;
    EXPECT_NEAR(s2.objective, s1.objective, 1e-9 * (1.0 + std::fabs(s1.objective))) << "instance " << c;
  }
}
