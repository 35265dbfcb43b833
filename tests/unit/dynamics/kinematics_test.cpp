// Tree kinematics of dyn::RobotModel: foot positions against the leg
// kinematics module (an independent closed form), the foot Jacobian and its
// bias term against finite differences along an exact constant-twist motion,
// and the spatial-algebra helpers against their 6x6 definitions.
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512
// reductions (_mm256_undefined_pd) used by inverse()/LLT.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <gtest/gtest.h>

#include "control/dynamics/robot_model.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "dyn_test_util.hpp"

using namespace omnileap;
using dyntest::randomState;

TEST(DynKinematics, FootPositionMatchesLegKinematicsAtIdentityBase) {
  const dyn::RobotModel m;
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    dyn::RobotState s = randomState(rng);
    s.orientation = Quat::Identity();
    s.position.setZero();
    for (int leg = 0; leg < 4; ++leg) {
      const Vec3 expect = kin::footInBody(leg, s.q.segment<3>(3 * leg));
      EXPECT_LT((m.footPositionWorld(s, leg) - expect).norm(), 1e-12) << "leg " << leg;
    }
  }
}

TEST(DynKinematics, FootPositionFollowsTheBasePose) {
  const dyn::RobotModel m;
  std::mt19937 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const dyn::RobotState s = randomState(rng);
    for (int leg = 0; leg < 4; ++leg) {
      const Vec3 expect = s.position + s.orientation * kin::footInBody(leg, s.q.segment<3>(3 * leg));
      EXPECT_LT((m.footPositionWorld(s, leg) - expect).norm(), 1e-12);
    }
  }
}

TEST(DynKinematics, ZeroPoseFootHangsBelowTheHip) {
  // Worked by hand: FL at q = 0 is at (0.19, 0.049 + 0.062 + 0.004, -0.404).
  const dyn::RobotModel m;
  const dyn::RobotState s;
  const Vec3 p = m.footPositionWorld(s, config::kFL);
  EXPECT_NEAR(p.x(), 0.19, 1e-12);
  EXPECT_NEAR(p.y(), 0.115, 1e-12);
  EXPECT_NEAR(p.z(), -0.404, 1e-12);
  const Vec3 pr = m.footPositionWorld(s, config::kRR);
  EXPECT_NEAR(pr.x(), -0.19, 1e-12);
  EXPECT_NEAR(pr.y(), -0.115, 1e-12);
}

TEST(DynKinematics, FootJacobianMatchesFiniteDifferences) {
  const dyn::RobotModel m;
  std::mt19937 rng(3);
  const double h = 1e-5;
  for (int trial = 0; trial < 50; ++trial) {
    const dyn::RobotState s = randomState(rng);
    const dyn::VecV v = dyntest::velocityOf(s);
    for (int leg = 0; leg < 4; ++leg) {
      dyn::Mat3V J;
      m.footJacobian(s, leg, J);
      const Vec3 fd = (m.footPositionWorld(dyntest::constantTwistState(s, h), leg) -
                       m.footPositionWorld(dyntest::constantTwistState(s, -h), leg)) / (2 * h);
      EXPECT_LT((J * v - fd).norm(), 1e-7 * (1.0 + fd.norm()));
      // Columns of other legs' joints are zero.
      for (int j = 0; j < 12; ++j) {
        if (j / 3 != leg) {
          EXPECT_EQ(J.col(6 + j).norm(), 0.0);
        }
      }
    }
  }
}

TEST(DynKinematics, FootVelocityAndBatchPositionsAgreeWithJacobianAndSingleCalls) {
  const dyn::RobotModel m;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const dyn::RobotState s = randomState(rng);
    Vec3 p[4];
    m.footPositionsWorld(s, p);
    for (int leg = 0; leg < 4; ++leg) {
      dyn::Mat3V J;
      m.footJacobian(s, leg, J);
      EXPECT_LT((m.footVelocityWorld(s, leg) - J * dyntest::velocityOf(s)).norm(), 1e-12);
      EXPECT_LT((p[leg] - m.footPositionWorld(s, leg)).norm(), 1e-15);
    }
  }
}

TEST(DynKinematics, FootJacobianJointBlockIsBodyRotatedLegJacobian) {
  const dyn::RobotModel m;
  std::mt19937 rng(4);
  for (int trial = 0; trial < 100; ++trial) {
    const dyn::RobotState s = randomState(rng);
    for (int leg = 0; leg < 4; ++leg) {
      dyn::Mat3V J;
      m.footJacobian(s, leg, J);
      const Mat3 expect = s.orientation.toRotationMatrix() * kin::footJacobian(leg, s.q.segment<3>(3 * leg));
      EXPECT_LT((J.block<3, 3>(0, 6 + 3 * leg) - expect).norm(), 1e-12);
    }
  }
}

TEST(DynKinematics, FootBiasAccelerationIsSecondDerivativeAtZeroVdot) {
  const dyn::RobotModel m;
  std::mt19937 rng(5);
  const double h = 1e-4;
  for (int trial = 0; trial < 50; ++trial) {
    const dyn::RobotState s = randomState(rng);
    for (int leg = 0; leg < 4; ++leg) {
      const Vec3 p0 = m.footPositionWorld(s, leg);
      const Vec3 pp = m.footPositionWorld(dyntest::constantTwistState(s, h), leg);
      const Vec3 pm = m.footPositionWorld(dyntest::constantTwistState(s, -h), leg);
      const Vec3 fd = (pp - 2 * p0 + pm) / (h * h);
      EXPECT_LT((m.footBiasAcceleration(s, leg) - fd).norm(), 2e-4 * (1.0 + fd.norm())) << fd.transpose();
    }
  }
}

TEST(Spatial, TransformOperationsMatchTheirMatrices) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    spatial::Transform X;
    X.E = Quat(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    X.r = Vec3(u(rng), u(rng), u(rng));
    const Mat6 M = X.matrix();
    Vec6 a, b;
    for (int i = 0; i < 6; ++i) a[i] = u(rng), b[i] = u(rng);
    EXPECT_LT((X.applyMotion(a) - M * a).norm(), 1e-13);
    EXPECT_LT((X.invApplyMotion(a) - M.inverse() * a).norm(), 1e-12);
    EXPECT_LT((X.transposeApplyForce(a) - M.transpose() * a).norm(), 1e-13);
    EXPECT_LT((X.applyForce(a) - M.inverse().transpose() * a).norm(), 1e-12);
    // Cross products: v x m = crm(v) m, v x* f = -crm(v)^T f.
    Mat6 crm = Mat6::Zero();
    crm.topLeftCorner<3, 3>() = skew(a.head<3>());
    crm.bottomRightCorner<3, 3>() = skew(a.head<3>());
    crm.bottomLeftCorner<3, 3>() = skew(a.tail<3>());
    EXPECT_LT((spatial::crossMotion(a, b) - crm * b).norm(), 1e-13);
    EXPECT_LT((spatial::crossForce(a, b) + crm.transpose() * b).norm(), 1e-13);
    // Inertia transform vs X^T I X on a random rigid inertia.
    const Mat3 Rr = Quat(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Mat3 Ic = Rr * Vec3(0.2 + u(rng) * 0.1, 0.3, 0.35).asDiagonal() * Rr.transpose();
    const spatial::RigidInertia I = spatial::RigidInertia::fromCom(1.5, Vec3(u(rng), u(rng), u(rng)), Ic);
    const Mat6 Ip = spatial::transformInertiaToParent(X, I.matrix());
    EXPECT_LT((Ip - M.transpose() * I.matrix() * M).norm(), 1e-12);
    EXPECT_LT((I * a - I.matrix() * a).norm(), 1e-13);
    // The coordinate-axis fast path on a joint transform, every axis and
    // sign, on a general symmetric (articulated-like) 6x6.
    Mat6 G;
    for (int r = 0; r < 6; ++r)
      for (int q = 0; q < 6; ++q) G(r, q) = u(rng);
    G = (G * G.transpose()).eval();
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {1.0, -1.0}) {
        Vec3 ax = Vec3::Zero();
        ax[axis] = sign;
        spatial::Transform J;
        J.E = spatial::rotationAboutAxisTransposed(ax, 3.0 * u(rng));
        J.r = X.r;
        const Mat6 Mj = J.matrix();
        EXPECT_LT((spatial::transformInertiaToParentAboutAxis(J, axis, G) - Mj.transpose() * G * Mj).norm(), 1e-12);
      }
    }
    // compose(a, b) == a * b.
    spatial::Transform Y;
    Y.E = Rr;
    Y.r = Vec3(u(rng), u(rng), u(rng));
    EXPECT_LT((spatial::compose(X, Y).matrix() - M * Y.matrix()).norm(), 1e-12);
  }
}
