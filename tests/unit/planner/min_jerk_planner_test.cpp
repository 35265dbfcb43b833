// The solved trajectory: boundary conditions, smoothness at the knots,
// optimality against an independent dense solve, evaluation, bad input and
// the Table I push duration.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "planner_test_util.hpp"

namespace {

using omnileap::Vec3;
namespace config = omnileap::config;
using namespace omnileap::plan;
using plan_test::polyDerivative;

double segDuration(const MinJerkTrajectory& tr, int s) { return tr.times.T[s + 1] - tr.times.T[s]; }

TEST(MinJerkPlanner, EndConditionsAreMet) {
  std::mt19937_64 rng(10);
  for (int trial = 0; trial < 2000; ++trial) {
    const PlanRequest r = plan_test::randomTable1Request(rng);
    MinJerkTrajectory tr;
    ASSERT_EQ(plan(r, config::kPlanner, tr), PlanStatus::kOk);
    TrajectorySample s0, s1;
    evaluate(tr, 0.0, s0);
    evaluate(tr, tr.times.T[3], s1);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(s0.p[a], r.p0[a], 1e-9);
      EXPECT_NEAR(s0.v[a], r.v0[a], 1e-9);
      EXPECT_NEAR(s0.a[a], r.a0[a], 1e-9);
      EXPECT_NEAR(s1.p[a], r.p_end[a], 1e-9);
      EXPECT_NEAR(s1.v[a], r.v_end[a], 1e-9);
      EXPECT_NEAR(s1.a[a], r.a_end[a], 1e-9);
    }
  }
}

TEST(MinJerkPlanner, InteriorKnotsSitOnTheTrapezoid) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const PlanRequest r = plan_test::randomTable1Request(rng);
    MinJerkTrajectory tr;
    ASSERT_EQ(plan(r, config::kPlanner, tr), PlanStatus::kOk);
    const double h[3] = {segDuration(tr, 0), segDuration(tr, 1), segDuration(tr, 2)};
    for (int a = 0; a < 3; ++a) {
      double p1, p2;
      trapezoidKnots(r.p0[a], r.v0[a], r.p_end[a], r.v_end[a], h, &p1, &p2);
      EXPECT_NEAR(tr.coeff[a][1][0], p1, 1e-12);
      EXPECT_NEAR(tr.coeff[a][2][0], p2, 1e-12);
    }
  }
}

// Smoothness at T1 and T2. p, v, a are continuous by construction (shared
// knot variables). Jerk and snap are continuous because v and a at the knot
// are free: the first variation of int jerk^2 contains, per interior knot,
// delta_a * [jerk] - delta_v * [snap] ([.] = jump across the knot), and it
// must vanish for every delta_v, delta_a. The position there is fixed, so
// the crackle (5th derivative) may jump; checking that it does for a
// generic case shows this test can tell the orders apart.
TEST(MinJerkPlanner, ContinuityUpToSnapAtTheKnots) {
  std::mt19937_64 rng(12);
  int crackle_jumps = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const PlanRequest r = plan_test::randomTable1Request(rng);
    MinJerkTrajectory tr;
    ASSERT_EQ(plan(r, config::kPlanner, tr), PlanStatus::kOk);
    for (int knot = 1; knot <= 2; ++knot) {
      const double h = segDuration(tr, knot - 1);
      for (int a = 0; a < 3; ++a) {
        const double* left = tr.coeff[a][knot - 1];
        const double* right = tr.coeff[a][knot];
        for (int d = 0; d <= 4; ++d) {
          const double l = polyDerivative(left, d, h);
          const double rr = polyDerivative(right, d, 0.0);
          // Derivative d scales like h^-d: tolerance relative to the size.
          EXPECT_NEAR(l, rr, 1e-9 * (1.0 + std::fabs(l))) << "knot " << knot << " axis " << a << " order " << d;
        }
        const double jump = polyDerivative(left, 5, h) - polyDerivative(right, 5, 0.0);
        if (std::fabs(jump) > 1e-3 * (1.0 + std::fabs(polyDerivative(left, 5, h)))) ++crackle_jumps;
      }
    }
  }
  EXPECT_GT(crackle_jumps, 1000);
}

TEST(MinJerkPlanner, ConstantVelocityIsAStraightLineWithZeroCost) {
  // v0 = v_end = v, a = 0, displacement v T: the trapezoid is flat (v_c = v),
  // the knots are on the line, and the line has zero jerk: the optimum.
  const SegmentTimes t{{0.0, 0.1, 0.25, 0.4}};
  PlanRequest r;
  r.p0 = Vec3(0.5, -0.2, 0.3);
  r.v0 = Vec3(0.3, -0.1, 0.2);
  r.a0.setZero();
  r.v_end = r.v0;
  r.a_end.setZero();
  r.p_end = r.p0 + r.v0 * 0.4;
  MinJerkTrajectory tr;
  ASSERT_EQ(planWithTimes(r, t, tr), PlanStatus::kOk);
  EXPECT_NEAR(jerkCost(tr), 0.0, 1e-18);
  for (int i = 0; i <= 40; ++i) {
    const double time = 0.01 * i;
    TrajectorySample s;
    evaluate(tr, time, s);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(s.p[a], r.p0[a] + r.v0[a] * time, 1e-12);
      EXPECT_NEAR(s.v[a], r.v0[a], 1e-12);
      EXPECT_NEAR(s.a[a], 0.0, 1e-10);
    }
  }
}

TEST(MinJerkPlanner, JerkCostMatchesQuadratureOfTheSampledJerk) {
  // 3-point Gauss-Legendre is exact for polynomials of degree 5; jerk^2 of a
  // quintic has degree 4. Sampled through evaluate(), not the coefficients.
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    MinJerkTrajectory tr;
    ASSERT_EQ(plan(plan_test::randomTable1Request(rng), config::kPlanner, tr), PlanStatus::kOk);
    double q = 0.0;
    for (int s = 0; s < 3; ++s) {
      const double half = 0.5 * segDuration(tr, s);
      const double mid = tr.times.T[s] + half;
      for (int k = 0; k < 3; ++k) {
        TrajectorySample smp;
        evaluate(tr, mid + half * gx[k], smp);
        q += gw[k] * half * smp.jerk.squaredNorm();
      }
    }
    EXPECT_NEAR(jerkCost(tr), q, 1e-9 * q);
  }
}

TEST(MinJerkPlanner, AgreesWithADenseKktSolve) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 300; ++trial) {
    const PlanRequest r = plan_test::randomTable1Request(rng);
    // Random (valid) times too, not only the allocated ones.
    SegmentTimes t;
    t.T[0] = 0.0;
    t.T[1] = plan_test::uniform(rng, 0.03, 0.3);
    t.T[2] = t.T[1] + plan_test::uniform(rng, 0.03, 0.3);
    t.T[3] = t.T[2] + plan_test::uniform(rng, 0.03, 0.3);
    MinJerkTrajectory tr;
    ASSERT_EQ(planWithTimes(r, t, tr), PlanStatus::kOk);
    const double h[3] = {t.T[1], t.T[2] - t.T[1], t.T[3] - t.T[2]};
    for (int a = 0; a < 3; ++a) {
      double p1, p2;
      trapezoidKnots(r.p0[a], r.v0[a], r.p_end[a], r.v_end[a], h, &p1, &p2);
      const Eigen::VectorXd c =
          plan_test::kktAxisSolve(t, r.p0[a], r.v0[a], r.a0[a], p1, p2, r.p_end[a], r.v_end[a], r.a_end[a]);
      for (int s = 0; s < 3; ++s) {
        const double* mine = tr.coeff[a][s];
        const double* ref = c.data() + 6 * s;
        // Compare p, v, a, jerk at both segment ends (scale-free: derivative d
        // compared relative to its own size).
        for (double tau : {0.0, h[s]})
          for (int d = 0; d <= 3; ++d) {
            const double x = polyDerivative(mine, d, tau);
            const double y = polyDerivative(ref, d, tau);
            EXPECT_NEAR(x, y, 1e-7 * (1.0 + std::fabs(y))) << "axis " << a << " seg " << s << " order " << d;
          }
      }
    }
  }
}

TEST(MinJerkPlanner, NoPerturbationOfTheFreeKnotsLowersTheCost) {
  // Cost as a dense function of the 12 knot values per axis (test's own M^-1
  // and Gram matrix). The free knots are v, a at T1 and T2 (indices 4, 5, 7, 8).
  const int free_idx[4] = {4, 5, 7, 8};
  std::mt19937_64 rng(15);
  for (int trial = 0; trial < 200; ++trial) {
    MinJerkTrajectory tr;
    ASSERT_EQ(plan(plan_test::randomTable1Request(rng), config::kPlanner, tr), PlanStatus::kOk);
    for (int a = 0; a < 3; ++a) {
      const Eigen::Matrix<double, 12, 1> k = plan_test::knotsOf(tr, a);
      const double j0 = plan_test::denseAxisCost(tr.times, k);
      // Gradient w.r.t. d_P by central differences (exact for a quadratic up
      // to rounding), relative to the curvature scale of each variable.
      for (int i : free_idx) {
        const double step = (i % 3 == 1) ? 1e-3 : 1e-1;  // velocity vs acceleration knots
        Eigen::Matrix<double, 12, 1> kp = k, km = k;
        kp(i) += step;
        km(i) -= step;
        const double jp = plan_test::denseAxisCost(tr.times, kp);
        const double jm = plan_test::denseAxisCost(tr.times, km);
        const double grad = (jp - jm) / (2.0 * step);
        const double curv = (jp + jm - 2.0 * j0) / (step * step);  // > 0: strictly convex
        ASSERT_GT(curv, 0.0);
        // |grad| relative to what a unit-size error in the knot would cost.
        EXPECT_LT(std::fabs(grad), 1e-6 * (curv * (i % 3 == 1 ? 1.0 : 10.0) + j0)) << "axis " << a << " knot " << i;
      }
      for (int p = 0; p < 50; ++p) {
        Eigen::Matrix<double, 12, 1> kp = k;
        for (int i : free_idx) kp(i) += (i % 3 == 1) ? plan_test::uniform(rng, -0.5, 0.5) : plan_test::uniform(rng, -20.0, 20.0);
        EXPECT_GE(plan_test::denseAxisCost(tr.times, kp), j0 * (1.0 - 1e-12));
      }
    }
  }
}

TEST(MinJerkPlanner, EvaluateClampsTime) {
  std::mt19937_64 rng(16);
  const PlanRequest r = plan_test::randomTable1Request(rng);
  MinJerkTrajectory tr;
  ASSERT_EQ(plan(r, config::kPlanner, tr), PlanStatus::kOk);
  TrajectorySample before, after, nan_t;
  evaluate(tr, -1.0, before);
  evaluate(tr, tr.times.T[3] + 5.0, after);
  evaluate(tr, std::numeric_limits<double>::quiet_NaN(), nan_t);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(before.p[a], r.p0[a], 1e-9);
    EXPECT_NEAR(before.v[a], r.v0[a], 1e-9);
    EXPECT_NEAR(nan_t.p[a], r.p0[a], 1e-9);
    EXPECT_NEAR(after.p[a], r.p_end[a], 1e-9);
    EXPECT_NEAR(after.v[a], r.v_end[a], 1e-9);
    EXPECT_NEAR(after.a[a], r.a_end[a], 1e-9);
  }
}

void expectFiniteHold(const MinJerkTrajectory& tr, const Vec3& expected_p) {
  const double* T = tr.times.T;
  EXPECT_EQ(T[0], 0.0);
  EXPECT_LT(T[0], T[1]);
  EXPECT_LT(T[1], T[2]);
  EXPECT_LT(T[2], T[3]);
  EXPECT_TRUE(std::isfinite(T[3]));
  for (double time : {0.0, 0.5 * T[1], T[1], 0.5 * (T[2] + T[3]), T[3], 10.0}) {
    TrajectorySample s;
    evaluate(tr, time, s);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(s.p[a], expected_p[a]);
      EXPECT_EQ(s.v[a], 0.0);
      EXPECT_EQ(s.a[a], 0.0);
      EXPECT_EQ(s.jerk[a], 0.0);
    }
  }
  EXPECT_EQ(jerkCost(tr), 0.0);
}

TEST(MinJerkPlanner, BadInputGivesAFiniteHold) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(17);
  const PlanRequest good = plan_test::randomTable1Request(rng);
  const SegmentTimes good_t{{0.0, 0.1, 0.2, 0.35}};
  MinJerkTrajectory tr;

  // Every field of the request, NaN and Inf in turn.
  for (int field = 0; field < 6; ++field)
    for (int a = 0; a < 3; ++a)
      for (double bad : {nan, inf, -inf}) {
        PlanRequest r = good;
        Vec3* f[6] = {&r.p0, &r.v0, &r.a0, &r.p_end, &r.v_end, &r.a_end};
        (*f[field])[a] = bad;
        EXPECT_EQ(planWithTimes(r, good_t, tr), PlanStatus::kBadInput);
        Vec3 hold_p = good.p0;
        if (field == 0) hold_p[a] = 0.0;  // a non-finite p0 component is held at 0
        expectFiniteHold(tr, hold_p);
        EXPECT_EQ(tr.times.T[3], 0.35);  // valid times are kept
        EXPECT_EQ(plan(r, config::kPlanner, tr), PlanStatus::kBadInput);
        expectFiniteHold(tr, hold_p);
      }

  // Bad times: T1 <= T0, T2 <= T1, T3 <= T2, T0 != 0, NaN, Inf.
  const SegmentTimes bad_times[] = {
      {{0.0, 0.0, 0.2, 0.3}},  {{0.0, -0.1, 0.2, 0.3}}, {{0.0, 0.2, 0.2, 0.3}},  {{0.0, 0.1, 0.3, 0.2}},
      {{0.1, 0.2, 0.3, 0.4}},  {{0.0, nan, 0.2, 0.3}},  {{0.0, 0.1, 0.2, inf}},  {{nan, 0.1, 0.2, 0.3}},
  };
  for (const SegmentTimes& t : bad_times) {
    EXPECT_EQ(planWithTimes(good, t, tr), PlanStatus::kBadInput);
    expectFiniteHold(tr, good.p0);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(tr.times.T[i], kHoldTimes.T[i]);
  }

  // Durations so short that h^-5 would overflow, segments under the minimum,
  // absurd push lengths: refused.
  const SegmentTimes refused[] = {
      {{0.0, 1e-200, 2e-200, 3e-200}},
      {{0.0, 0.1, 0.1 + 0.5 * kMinSegmentDuration, 0.3}},
      {{0.0, 0.1, 0.2, 2.0 * kMaxPushDuration}},
  };
  for (const SegmentTimes& t : refused) {
    EXPECT_EQ(planWithTimes(good, t, tr), PlanStatus::kBadInput);
    expectFiniteHold(tr, good.p0);
  }

  // Finite but out-of-range magnitudes (they could overflow the coefficients).
  PlanRequest huge = good;
  huge.v_end.x() = 1e300;
  EXPECT_EQ(planWithTimes(huge, good_t, tr), PlanStatus::kBadInput);
  expectFiniteHold(tr, good.p0);
  huge = good;
  huge.p0.z() = 2.0 * kMaxInputMagnitude;
  EXPECT_EQ(planWithTimes(huge, good_t, tr), PlanStatus::kBadInput);
  expectFiniteHold(tr, huge.p0);  // finite p0 is held as it is
}

TEST(MinJerkPlanner, AllocateTimesIsValidForNonFiniteInput) {
  PlanRequest r;
  r.p0 = Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.3);
  r.v0.setZero();
  r.a0.setZero();
  r.p_end = Vec3(0.1, 0.0, 0.3);
  r.v_end.setZero();
  r.a_end.setZero();
  const SegmentTimes t = allocateTimes(r, config::kPlanner);
  EXPECT_EQ(t.T[0], 0.0);
  EXPECT_LT(t.T[0], t.T[1]);
  EXPECT_LT(t.T[1], t.T[2]);
  EXPECT_LT(t.T[2], t.T[3]);
  EXPECT_LE(t.T[3], config::kPlanner.t_max);
}

TEST(MinJerkPlanner, NoEigenHeapUseInPlanOrEvaluate) {
  // With EIGEN_RUNTIME_NO_MALLOC an Eigen allocation would assert here.
  std::mt19937_64 rng(19);
  const PlanRequest r = plan_test::randomTable1Request(rng);
  MinJerkTrajectory tr;
  TrajectorySample s;
  Eigen::internal::set_is_malloc_allowed(false);
  const PlanStatus st = plan(r, config::kPlanner, tr);
  evaluate(tr, 0.1, s);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(st, PlanStatus::kOk);
}

TEST(MinJerkPlanner, Table1PushesStayUnderHalfASecond) {
  std::mt19937_64 rng(18);
  double longest = 0.0;
  for (int trial = 0; trial < 100000; ++trial) {
    const PlanRequest r = plan_test::randomTable1Request(rng);
    MinJerkTrajectory tr;
    ASSERT_EQ(plan(r, config::kPlanner, tr), PlanStatus::kOk);
    const double* T = tr.times.T;
    ASSERT_EQ(T[0], 0.0);
    ASSERT_LT(T[0], T[1]);
    ASSERT_LT(T[1], T[2]);
    ASSERT_LT(T[2], T[3]);
    ASSERT_LE(T[3], 0.5);
    ASSERT_GE(T[3], config::kPlanner.t_min);
    ASSERT_LE(T[3], config::kPlanner.t_max);
    longest = std::fmax(longest, T[3]);
  }
  EXPECT_LT(longest, 0.5);
}

}  // namespace
