// Leg kinematics: known frames worked out by hand, IK(FK(q)) = q over the
// workspace, and the analytic Jacobian against central finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/kinematics/leg_kinematics.hpp"

using namespace omnileap;

namespace {
const auto& G = config::kRobot.leg;
const double kLat = G.abad_link + G.knee_link_y_offset;  // 0.066 m on the Mini Cheetah
}  // namespace

TEST(LegKinematics, ZeroPoseHangsStraightDown) {
  // q = 0: the foot is (l2 + l3) below the hip, which is kLat outboard.
  for (int leg = 0; leg < 4; ++leg) {
    const Vec3 p = kin::footInBody(leg, Vec3::Zero());
    EXPECT_NEAR(p.x(), config::frontSign(leg) * G.abad_location.x, 1e-12);
    EXPECT_NEAR(p.y(), config::sideSign(leg) * (G.abad_location.y + kLat), 1e-12);
    EXPECT_NEAR(p.z(), -(G.hip_link + G.knee_link), 1e-12);
  }
}

TEST(LegKinematics, KneeAtRightAnglePointsLowerLegForward) {
  // hip 0, knee +pi/2: lower leg horizontal, pointing forward (+x).
  const Vec3 p = kin::footInBody(config::kFL, Vec3(0, 0, M_PI / 2));
  EXPECT_NEAR(p.x(), G.abad_location.x + G.knee_link, 1e-12);
  EXPECT_NEAR(p.z(), -G.hip_link, 1e-12);
}

TEST(LegKinematics, PositiveHipSwingsFootForward) {
  const Vec3 p = kin::footInBody(config::kRR, Vec3(0, M_PI / 2, 0));
  EXPECT_NEAR(p.x(), -G.abad_location.x + G.hip_link + G.knee_link, 1e-12);
  EXPECT_NEAR(p.z(), 0.0, 1e-12);
}

TEST(LegKinematics, PositiveAbadRollsLeftLegOutward) {
  // abad +pi/2 about +x takes a straight left leg from pointing down to
  // pointing left (+y); the lateral offset then points up (+z).
  const Vec3 p = kin::footInBody(config::kFL, Vec3(M_PI / 2, 0, 0));
  EXPECT_NEAR(p.y(), G.abad_location.y + G.hip_link + G.knee_link, 1e-12);
  EXPECT_NEAR(p.z(), kLat, 1e-12);
}

TEST(LegKinematics, StandingPostureIsAboutTwentyEightCentimetres) {
  Vec3 q(config::kStandJoint[0], config::kStandJoint[1], config::kStandJoint[2]);
  const Vec3 p = kin::footInBody(config::kFR, q);
  // -(l2 cos 0.8 + l3 cos 0.8) = -0.404 * 0.6967 = -0.2815
  EXPECT_NEAR(p.z(), -(G.hip_link + G.knee_link) * std::cos(0.8), 1e-12);
  EXPECT_NEAR(p.z(), -0.2815, 1e-3);
}

TEST(LegKinematics, InverseOfForwardOverWorkspace) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> abad(-0.8, 0.8), hip(-1.8, 1.2), knee(0.3, 2.6);
  int n = 0;
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < 5000; ++k) {
      const Vec3 q(abad(rng), hip(rng), knee(rng));
      const Vec3 p = kin::footInBody(leg, q);
      // The IK branch assumes the foot below the hip in the abad frame.
      const kin::LegParams lp = kin::legParams(leg);
      const Vec3 u = Eigen::AngleAxisd(-q[0], Vec3::UnitX()) * (p - lp.abad_location);
      if (u.z() > -0.02) continue;
      Vec3 qi;
      ASSERT_EQ(kin::inverseKinematics(leg, p, qi), kin::IkStatus::kOk);
      EXPECT_LT((qi - q).norm(), 1e-9) << "leg " << leg << " q " << q.transpose();
      ++n;
    }
  }
  EXPECT_GT(n, 15000);
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  const double h = 1e-6;
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < 2000; ++k) {
      const Vec3 q(u(rng), u(rng), u(rng));
      const Mat3 J = kin::footJacobian(leg, q);
      Mat3 Jfd;
      for (int j = 0; j < 3; ++j) {
        Vec3 dq = Vec3::Zero();
        dq[j] = h;
        Jfd.col(j) = (kin::footInBody(leg, q + dq) - kin::footInBody(leg, q - dq)) / (2 * h);
      }
      EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(LegKinematics, UnreachableTargetIsFlaggedAndFinite) {
  Vec3 q;
  EXPECT_EQ(kin::inverseKinematics(config::kFR, Vec3(0.19, -0.1, -1.0), q),
            kin::IkStatus::kOutOfReach);
  EXPECT_TRUE(q.allFinite());
  // Fully stretched: the result reaches the boundary point straight below.
  EXPECT_NEAR(q[2], 0.0, 1e-12);
  EXPECT_EQ(kin::inverseKinematics(config::kFR, Vec3(NAN, 0, 0), q), kin::IkStatus::kBadInput);
  EXPECT_TRUE(q.allFinite());
}
