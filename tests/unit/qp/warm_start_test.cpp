// Warm start (solve(p, guess, s)): on smooth VMC trajectories the warm
// solve from the previous tick's answer must give the cold solve's optimum,
// and wrong, infeasible or inconsistent guesses must fall back to a cold
// start (lastWarmStartUsed() false) with the same optimum.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control/qp/dense_qp_sizes.hpp"
#include "tests/unit/qp/kkt_check.hpp"
#include "tests/unit/qp/vmc_instances.hpp"

using namespace omnileap::qp;
using Problem = QpProblem<12, 20>;
using Solution = QpSolution<12, 20>;

namespace {

double kktWorst(const Problem& p, const Solution& s) {
  return qptest::kkt(p.H, p.g, p.A, p.lb, p.ub, s.x, s.y).worst();
}

// A guess whose active rows are `rows` on `sides` (+1 lower, -1 upper bound).
Solution guessOf(std::initializer_list<std::pair<int, int>> rows_sides) {
  Solution g;
  for (auto [i, side] : rows_sides) g.y(i) = side > 0 ? -1.0 : 1.0;
  return g;
}

}  // namespace

// 8 trajectories (qp-gen --mode traj) x 1500 ticks: the warm solve (guess = its own previous
// answer, the same object) equals the cold solve to 1e-9 N, with KKT to
// 1e-8; on such smooth data a non-empty guess is kept on most ticks (it is
// wrong only when the active set changes) and the warm solves need fewer
// active-set changes in total.
TEST(QpWarmStart, TrajectoriesMatchColdSolve) {
  qptest::VmcRandom rng(20240601);
  DenseQpSolver<12, 20> cold, warm;
  long guessed = 0, kept = 0, it_cold = 0, it_warm = 0;
  for (int traj = 0; traj < 8; ++traj) {
    const qptest::VmcTrajectory tr(rng);
    Solution sc, sw;  // sw starts with y = 0: no guess on the first tick
    for (int k = 0; k < 1500; ++k) {
      const Problem p = omnileap::qpgen::buildVmcQp(tr.at(k)).p;
      const bool has_guess = sw.y.cwiseAbs().maxCoeff() > 0.0;
      ASSERT_EQ(cold.solve(p, sc), QpStatus::kOptimal);
      ASSERT_EQ(warm.solve(p, sw, sw), QpStatus::kOptimal) << "traj " << traj << " tick " << k;
      ASSERT_LE((sw.x - sc.x).cwiseAbs().maxCoeff(), 1e-9) << "traj " << traj << " tick " << k;
      ASSERT_LE(kktWorst(p, sw), 1e-8) << "traj " << traj << " tick " << k;
      guessed += has_guess;
      kept += warm.lastWarmStartUsed();
      EXPECT_TRUE(has_guess || !warm.lastWarmStartUsed());
      it_cold += sc.iterations;
      it_warm += sw.iterations;
    }
  }
  EXPECT_GT(kept, guessed * 9 / 10) << kept << " of " << guessed;
  EXPECT_LT(it_warm, it_cold);
}

// The optimum's own active set as the guess: kept (when not empty), and no
// further changes are needed beyond re-adding those rows.
TEST(QpWarmStart, ExactGuessIsKept) {
  qptest::VmcRandom rng(7);
  DenseQpSolver<12, 20> solver;
  for (int n = 0; n < 500; ++n) {
    const Problem p = qptest::makeVmcQp(rng).p;
    Solution sc, sw;
    ASSERT_EQ(solver.solve(p, sc), QpStatus::kOptimal);
    int active = 0;
    for (int i = 0; i < 20; ++i) active += sc.y(i) != 0.0;
    ASSERT_EQ(solver.solve(p, sc, sw), QpStatus::kOptimal);
    EXPECT_EQ(solver.lastWarmStartUsed(), active > 0) << n;  // no active row: no guess
    EXPECT_EQ(sw.iterations, active) << n;
    EXPECT_LE((sw.x - sc.x).cwiseAbs().maxCoeff(), 1e-9) << n;
  }
}

// Wrong guesses: each must be rejected (cold start) and give the cold optimum.
TEST(QpWarmStart, InconsistentGuessesFallBackToCold) {
  qptest::VmcRandom rng(11);
  DenseQpSolver<12, 20> solver;
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    const Problem p = qptest::makeVmcQp(rng).p;
    Solution sc;
    ASSERT_EQ(solver.solve(p, sc), QpStatus::kOptimal);
    auto expectCold = [&](const Solution& guess, const char* what) {
      Solution sw;
      ASSERT_EQ(solver.solve(p, guess, sw), QpStatus::kOptimal) << what << " " << n;
      EXPECT_FALSE(solver.lastWarmStartUsed()) << what << " " << n;
      EXPECT_LE((sw.x - sc.x).cwiseAbs().maxCoeff(), 1e-9) << what << " " << n;
      EXPECT_LE(kktWorst(p, sw), 1e-8) << what << " " << n;
      ++checked;
    };
    // Every foot at fz = 250: far above any optimum here (sum fz <= 9 (40 + 9.81)
    // = 449 N < 1000 N), so those multipliers come out with the wrong sign.
    expectCold(guessOf({{4, -1}, {9, -1}, {14, -1}, {19, -1}}), "fz = 250 everywhere");
    // A side with an infinite bound (row 5f+1 has ub = +inf): infeasible guess.
    expectCold(guessOf({{1, -1}}), "infinite bound");
    // All 20 rows on their finite side: more rows than variables, dependent.
    Solution all;
    for (int f = 0; f < 4; ++f) {
      all.y(5 * f) = 1;       // fx - mu fz <= 0
      all.y(5 * f + 1) = -1;  // fx + mu fz >= 0
      all.y(5 * f + 2) = 1;
      all.y(5 * f + 3) = -1;
      all.y(5 * f + 4) = -1;  // fz >= 5
    }
    expectCold(all, "dependent rows");
  }
  EXPECT_EQ(checked, 900);
}

// With equality rows (a swing foot: 0 <= fz <= 0) a rejected guess restarts
// the whole solve; NaN and zero multipliers in the guess are no guess.
TEST(QpWarmStart, EqualitiesAndNonFiniteGuesses) {
  qptest::VmcRandom rng(13);
  DenseQpSolver<12, 20> solver;
  for (int n = 0; n < 200; ++n) {
    Problem p = qptest::makeVmcQp(rng).p;
    p.lb(19) = 0;  // foot RL off the ground: fz = 0, and the cone rows pin fx = fy = 0
    p.ub(19) = 0;
    Solution sc, sw;
    ASSERT_EQ(solver.solve(p, sc), QpStatus::kOptimal);
    EXPECT_NEAR(sc.x(11), 0.0, 1e-9);
    ASSERT_EQ(solver.solve(p, guessOf({{4, -1}, {9, -1}, {14, -1}}), sw), QpStatus::kOptimal);
    EXPECT_FALSE(solver.lastWarmStartUsed());
    EXPECT_LE((sw.x - sc.x).cwiseAbs().maxCoeff(), 1e-9) << n;
    ASSERT_EQ(solver.solve(p, sc, sw), QpStatus::kOptimal);
    EXPECT_TRUE(solver.lastWarmStartUsed()) << n;
    EXPECT_LE((sw.x - sc.x).cwiseAbs().maxCoeff(), 1e-9) << n;
    Solution nan_guess;
    nan_guess.y.setConstant(std::numeric_limits<double>::quiet_NaN());
    ASSERT_EQ(solver.solve(p, nan_guess, sw), QpStatus::kOptimal);
    EXPECT_FALSE(solver.lastWarmStartUsed());
    EXPECT_LE((sw.x - sc.x).cwiseAbs().maxCoeff(), 1e-9) << n;
  }
}

// Statuses are the cold solve's: bad input and infeasibility with a guess.
TEST(QpWarmStart, StatusesWithGuess) {
  qptest::VmcRandom rng(17);
  Problem p = qptest::makeVmcQp(rng).p;
  DenseQpSolver<12, 20> solver;
  Solution sc, sw;
  ASSERT_EQ(solver.solve(p, sc), QpStatus::kOptimal);
  Problem bad = p;
  bad.H(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(bad, sc, sw), QpStatus::kBadInput);
  Problem unordered = p;
  unordered.lb(9) = 260;  // lb > ub
  EXPECT_EQ(solver.solve(unordered, sc, sw), QpStatus::kBadInput);
  // Contradictory rows: fz_FR = 10 (row 4) and 20 <= fz_FR <= 30 (row 9 rewritten).
  Problem contra = p;
  contra.lb(4) = 10;
  contra.ub(4) = 10;  // fz_FR = 10
  contra.A.row(9).setZero();
  contra.A(9, 2) = 1;  // row 9 now reads fz_FR too
  contra.lb(9) = 20;
  contra.ub(9) = 30;
  EXPECT_EQ(solver.solve(contra, sc, sw), QpStatus::kInfeasible);
  EXPECT_EQ(sw.x.cwiseAbs().maxCoeff(), 0.0);
}
