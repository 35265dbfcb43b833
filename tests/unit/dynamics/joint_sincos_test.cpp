// dyn::sinCosLanes (four angles per SIMD lane group) against libm: within
// 2 ulp of 1 absolute on a dense sweep of the joint range and beyond, exact
// relative accuracy for tiny angles, the quadrant boundaries (multiples of
// pi/4, where the reduction switches polynomial and sign), and the libm
// fallback for huge and non-finite angles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "control/dynamics/joint_sincos.hpp"
#include "control/dynamics/leg_trig_kinematics.hpp"

using namespace omnileap;

namespace {

double worstAbs(const double* x, int n) {
  double worst = 0.0;
  for (int b = 0; b + 12 <= n; b += 12) {
    double s[12], c[12];
    dyn::sinCosLanes<12>(x + b, s, c);
    for (int i = 0; i < 12; ++i) {
      worst = std::max(worst, std::fabs(s[i] - std::sin(x[b + i])));
      worst = std::max(worst, std::fabs(c[i] - std::cos(x[b + i])));
    }
  }
  return worst;
}

}  // namespace

TEST(JointSinCos, MatchesLibmOverTheJointRangeAndBeyond) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> x(120000);
  for (size_t i = 0; i < x.size(); ++i) x[i] = (i % 3 == 0 ? 4.0 : i % 3 == 1 ? 40.0 : 4000.0) * U(rng);
  EXPECT_LE(worstAbs(x.data(), int(x.size())), 4e-16);
}

TEST(JointSinCos, QuadrantBoundariesAndTinyAngles) {
  std::vector<double> x;
  for (int k = -40; k <= 40; ++k) {
    const double b = k * M_PI / 4.0;
    for (double d : {-1e-9, -1e-15, 0.0, 1e-15, 1e-9}) x.push_back(b + d);
  }
  while (x.size() % 12) x.push_back(0.0);
  EXPECT_LE(worstAbs(x.data(), int(x.size())), 4e-16);
  // Tiny angles: sin x = x to the last bit (relative), cos x = 1.
  double t[12] = {1e-300, -1e-300, 1e-20, -1e-20, 1e-10, -1e-10, 3e-8, -3e-8, 0.0, -0.0, 1e-5, -1e-5};
  double s[12], c[12];
  dyn::sinCosLanes<12>(t, s, c);
  for (int i = 0; i < 12; ++i) {
    if (t[i] == 0.0) {
      EXPECT_EQ(s[i], 0.0);
    } else {
      EXPECT_LE(std::fabs(s[i] - std::sin(t[i])), 1.2e-16 * std::fabs(t[i])) << t[i];
    }
    EXPECT_LE(std::fabs(c[i] - std::cos(t[i])), 1.2e-16) << t[i];
  }
}

TEST(JointSinCos, HugeAndNonFiniteAnglesTakeLibm) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double x[4] = {2e5, -1e12, inf, nan};
  double s[4], c[4];
  dyn::sinCosLanes<4>(x, s, c);
  EXPECT_EQ(s[0], std::sin(x[0]));
  EXPECT_EQ(c[0], std::cos(x[0]));
  EXPECT_EQ(s[1], std::sin(x[1]));
  EXPECT_EQ(c[1], std::cos(x[1]));
  EXPECT_TRUE(std::isnan(s[2]) && std::isnan(c[2]));
  EXPECT_TRUE(std::isnan(s[3]) && std::isnan(c[3]));
}

// The closed-form leg kinematics on joint cos/sin (leg_trig_kinematics.hpp,
// angle sums for hip + knee) against kin::footPositionAndJacobian.
TEST(LegTrigKinematics, EqualsTheLegKinematicsOfControlKinematics) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-3.5, 3.5);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    double q[12], s[12], c[12];
    for (double& x : q) x = U(rng);
    dyn::sinCosLanes<12>(q, s, c);
    for (int leg = 0; leg < 4; ++leg) {
      const kin::LegParams p = kin::legParams(leg);
      Vec3 pos, pos_ref;
      Mat3 J, J_ref;
      dyn::footPositionAndJacobian(p, dyn::legTrig(c, s, leg), pos, J);
      kin::footPositionAndJacobian(p, Vec3(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]), pos_ref, J_ref);
      worst = std::max({worst, (pos - pos_ref).lpNorm<Eigen::Infinity>(), (J - J_ref).lpNorm<Eigen::Infinity>()});
    }
  }
  EXPECT_LT(worst, 1e-12);
}
