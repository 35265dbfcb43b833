// Building blocks checked against hand-derived results: the quintic boundary
// map, the segment jerk cost, the trapezoid knots and the time allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/planner/quintic_segment.hpp"
#include "planner_test_util.hpp"

namespace {

using omnileap::Vec3;
namespace config = omnileap::config;
using namespace omnileap::plan;

TEST(Quintic, RestToRestIsTheClassicMinimumJerkProfile) {
  // Flash & Hogan: p(s) = D (10 s^3 - 15 s^4 + 6 s^5), s = tau / h.
  const double D = 0.37, h = 0.8;
  const double b[6] = {0.0, 0.0, 0.0, D, 0.0, 0.0};
  double c[6];
  quinticFromBoundary(b, h, c);
  EXPECT_DOUBLE_EQ(c[0], 0.0);
  EXPECT_DOUBLE_EQ(c[1], 0.0);
  EXPECT_DOUBLE_EQ(c[2], 0.0);
  EXPECT_NEAR(c[3], 10.0 * D / std::pow(h, 3), 1e-12);
  EXPECT_NEAR(c[4], -15.0 * D / std::pow(h, 4), 1e-12);
  EXPECT_NEAR(c[5], 6.0 * D / std::pow(h, 5), 1e-12);
  // jerk = D/h^3 (60 - 360 s + 360 s^2); its square integrates to 720 D^2 / h^5.
  EXPECT_NEAR(quinticJerkCost(c, h), 720.0 * D * D / std::pow(h, 5), 1e-9);
}

TEST(Quintic, BoundaryValuesAreReproduced) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    double b[6];
    for (double& x : b) x = plan_test::uniform(rng, -3.0, 3.0);
    const double h = plan_test::uniform(rng, 0.02, 2.0);
    double c[6];
    quinticFromBoundary(b, h, c);
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(plan_test::polyDerivative(c, d, 0.0), b[d], 1e-9 * std::pow(h, -d));
      EXPECT_NEAR(plan_test::polyDerivative(c, d, h), b[3 + d], 1e-9 * std::pow(h, -d));
    }
  }
}

TEST(Quintic, UnitHessianMatchesTheDenseQuadraticForm) {
  // b^T K b / h^5 on scaled boundary values == c^T Q c with c = M^-1 b.
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix<double, 6, 1> b;
    for (int i = 0; i < 6; ++i) b(i) = plan_test::uniform(rng, -1.0, 1.0);
    const double h = plan_test::uniform(rng, 0.05, 1.5);
    const Eigen::Matrix<double, 6, 1> c = plan_test::boundaryMatrix(h).fullPivLu().solve(b);
    const double dense = c.dot(plan_test::jerkGram(h) * c);
    double form = 0.0;
    for (int m = 0; m < 6; ++m)
      for (int n = 0; n < 6; ++n)
        form += b(m) * b(n) * kUnitJerkHessian[m][n] * std::pow(h, kBoundaryOrder[m] + kBoundaryOrder[n] - 5);
    EXPECT_NEAR(form, dense, 1e-9 * std::fabs(dense) + 1e-12);
  }
}

TEST(Trapezoid, HandWorkedRestToRest) {
  // 1 m in three 1 s phases from and to rest: v_c = 1 / (0.5 + 1 + 0.5) = 0.5,
  // ramp covers 0.25 m, hold 0.5 m.
  const double h[3] = {1.0, 1.0, 1.0};
  double p1, p2;
  const double vc = trapezoidKnots(2.0, 0.0, 3.0, 0.0, h, &p1, &p2);
  EXPECT_DOUBLE_EQ(vc, 0.5);
  EXPECT_DOUBLE_EQ(p1, 2.25);
  EXPECT_DOUBLE_EQ(p2, 2.75);
}

TEST(Trapezoid, VerticalTakeoffCrouchesFirst) {
  // No net displacement, take-off at 3 m/s after phases (0.1, 0.1, 0.1):
  // v_c = (0 - 0.5 * 3 * 0.1) / 0.2 = -0.75, so the CoM dips by
  // 0.75 * (0.05 + 0.1) = 0.1125 m before the last ramp.
  const double h[3] = {0.1, 0.1, 0.1};
  double p1, p2;
  const double vc = trapezoidKnots(0.0, 0.0, 0.0, 3.0, h, &p1, &p2);
  EXPECT_NEAR(vc, -0.75, 1e-15);
  EXPECT_NEAR(p1, -0.0375, 1e-15);
  EXPECT_NEAR(p2, -0.1125, 1e-15);
  // The last ramp (-0.75 -> 3 m/s) closes the gap: mean velocity * h3 = 0.1125.
  EXPECT_NEAR(p2 + 0.5 * (vc + 3.0) * h[2], 0.0, 1e-15);
}

TEST(TimeAllocation, HandWorkedFromRest) {
  // x: D = 0.1 from and to rest; y, z idle. v_c = D / (c T) with
  // c = f1/2 + f2 + f3/2, ramp acceleration v_c / (f1 T) = a gives
  // T = sqrt(D / (c f1 a)).
  config::PlannerParams p{{0.25, 0.5, 0.25}, 0.05, 0.49, 3.0};
  PlanRequest r;
  r.p0 = Vec3(1.0, 2.0, 0.3);
  r.v0.setZero();
  r.a0.setZero();
  r.p_end = r.p0 + Vec3(0.1, 0.0, 0.0);
  r.v_end.setZero();
  r.a_end.setZero();
  const double c = 0.125 + 0.5 + 0.125;
  const double expected = std::sqrt(0.1 / (c * 0.25 * 3.0));  // 0.4216 s
  const SegmentTimes t = allocateTimes(r, p);
  EXPECT_NEAR(t.T[3], expected, 1e-12);
  EXPECT_DOUBLE_EQ(t.T[0], 0.0);
  EXPECT_NEAR(t.T[1], 0.25 * expected, 1e-12);
  EXPECT_NEAR(t.T[2], 0.75 * expected, 1e-12);
  // Clamps: a huge limit gives t_min, a tiny one t_max.
  p.a_xy_max = 1e6;
  EXPECT_DOUBLE_EQ(allocateTimes(r, p).T[3], 0.05);
  p.a_xy_max = 1e-6;
  EXPECT_DOUBLE_EQ(allocateTimes(r, p).T[3], 0.49);
}

TEST(TimeAllocation, RampsRespectTheLimitAndTouchItWhenUnclamped) {
  const auto& params = config::kPlanner;
  std::mt19937_64 rng(3);
  int unclamped = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const PlanRequest r = plan_test::randomTable1Request(rng);
    const SegmentTimes t = allocateTimes(r, params);
    const double h[3] = {t.T[1] - t.T[0], t.T[2] - t.T[1], t.T[3] - t.T[2]};
    double worst = 0.0;
    for (int axis = 0; axis < 2; ++axis) {
      double p1, p2;
      const double vc = trapezoidKnots(r.p0[axis], r.v0[axis], r.p_end[axis], r.v_end[axis], h, &p1, &p2);
      worst = std::fmax(worst, std::fabs(vc - r.v0[axis]) / h[0]);
      worst = std::fmax(worst, std::fabs(r.v_end[axis] - vc) / h[2]);
    }
    if (t.T[3] < params.t_max) {
      ASSERT_LE(worst, params.a_xy_max * (1.0 + 1e-9));
    }
    if (t.T[3] > params.t_min && t.T[3] < params.t_max) {
      // The shortest admissible push: one ramp sits on the limit.
      ++unclamped;
      ASSERT_NEAR(worst, params.a_xy_max, 1e-9 * params.a_xy_max);
    }
  }
  EXPECT_GT(unclamped, 100);  // the property above was really exercised
}

}  // namespace
