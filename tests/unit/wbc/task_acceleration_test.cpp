// The kinematic half: attitude error and base PD accelerations in frames
// worked out by hand, and the contact-consistent leg accelerations.
#include <gtest/gtest.h>

#include "control/wbc/task_acceleration.hpp"
#include "tests/unit/wbc/wbc_test_util.hpp"

namespace omnileap::wbc::test {
namespace {

Mat3 rot(double angle, const Vec3& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

TEST(AttitudeError, RollPitchYawByHand) {
  // Rolled +0.1 about x: the correction is -0.1 about x.
  EXPECT_NEAR((attitudeError(rot(0.1, Vec3::UnitX()), 0.0) - Vec3(-0.1, 0, 0)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((attitudeError(rot(-0.2, Vec3::UnitY()), 0.0) - Vec3(0, 0.2, 0)).norm(), 0.0, 1e-14);
  // Yaw 0.2 with a reference of 0.5: +0.3 about z.
  EXPECT_NEAR((attitudeError(rot(0.2, Vec3::UnitZ()), 0.5) - Vec3(0, 0, 0.3)).norm(), 0.0, 1e-14);
  // Wrap-around: yaw 3.0 with reference -3.0 is 2 pi - 6 = 0.283 the short way.
  EXPECT_NEAR((attitudeError(rot(3.0, Vec3::UnitZ()), -3.0) - Vec3(0, 0, 2 * M_PI - 6.0)).norm(), 0.0, 1e-12);
  // Held yaw, tilted about a horizontal axis: the error is that axis (world frame).
  const Vec3 axis = Vec3(1, 1, 0).normalized();
  const Mat3 R = rot(0.7, Vec3::UnitZ()) * rot(0.0, axis);
  EXPECT_NEAR(attitudeError(R, 0.7).norm(), 0.0, 1e-14);
  const Mat3 R2 = rot(0.25, axis) * rot(0.7, Vec3::UnitZ());
  EXPECT_NEAR((attitudeError(R2, 0.7) + 0.25 * axis).norm(), 0.0, 1e-13);
}

TEST(BaseTask, RestoringAngularAccelerationForATiltedBody) {
  const BaseTaskGains g = baseTaskGains(config::kWbc);
  dyn::RobotState s;
  const Mat3 R = rot(0.1, Vec3::UnitX());
  s.orientation = Quat(R);
  const Vec6 a = baseTaskAcceleration(s, R, s.position, Vec3::Zero(), 0.0, g);
  // Body x = world x for a roll: omegadot_body = (-kp 0.1, 0, 0).
  EXPECT_NEAR(a(0), -config::kWbc.kp_ori[0] * 0.1, 1e-12);
  EXPECT_NEAR(a(1), 0.0, 1e-12);
  EXPECT_NEAR(a(2), 0.0, 1e-12);
  EXPECT_NEAR(a.tail<3>().norm(), 0.0, 1e-12);
}

TEST(BaseTask, PositionAndVelocityTermsInTheBodyFrame) {
  const BaseTaskGains g = baseTaskGains(config::kWbc);
  dyn::RobotState s;
  // Yawed 90 degrees: body x = world y, body y = -world x.
  const Mat3 R = rot(M_PI / 2, Vec3::UnitZ());
  s.orientation = Quat(R);
  s.position = Vec3(1.0, 2.0, 0.25);
  s.v_body = Vec3(0.5, 0.0, -1.0);     // world velocity (0, 0.5, -1)
  s.omega_body = Vec3(0.0, 0.0, 0.2);  // pure yaw rate
  const Vec3 p_ref(1.0, 2.0, 0.28);
  const Vec6 a = baseTaskAcceleration(s, R, p_ref, Vec3::Zero(), M_PI / 2, g);
  const Vec3 a_world(0.0, -config::kWbc.kd_pos[1] * 0.5,
                     config::kWbc.kp_pos[2] * 0.03 + config::kWbc.kd_pos[2] * 1.0);
  // R^T a_world: body x <- world y, body y <- -world x; minus omega x v = (0,0,0.2) x (0.5,0,-1) = (0, 0.1, 0).
  const Vec3 expect(a_world.y(), -a_world.x() - 0.1, a_world.z());
  EXPECT_NEAR((a.tail<3>() - expect).norm(), 0.0, 1e-12);
  // Yaw rate damped: alpha_world = -kd_z 0.2 about z = body z.
  EXPECT_NEAR((a.head<3>() - Vec3(0, 0, -config::kWbc.kd_ori[2] * 0.2)).norm(), 0.0, 1e-12);
}

TEST(LegAcceleration, ExactSolveAndDampedNearSingular) {
  Mat3 J;
  J << 0.0, 0.2, 0.1, -0.1, 0.0, 0.0, 0.0, 0.1, 0.2;
  const Vec3 rhs(1.0, -2.0, 0.5);
  Vec3 qdd;
  EXPECT_TRUE(solveLegAcceleration(J, rhs, 1e-4, 0.02, qdd));
  EXPECT_NEAR((J * qdd - rhs).norm(), 0.0, 1e-12);
  // A stretched leg: rank 2. The damped answer is finite and solves the
  // normal equations (J'J + l^2 I) qdd = J' rhs.
  Mat3 Js;
  Js << 0.0, 0.4, 0.4, -0.1, 0.0, 0.0, 0.0, 0.0, 0.0;
  EXPECT_FALSE(solveLegAcceleration(Js, rhs, 1e-4, 0.02, qdd));
  EXPECT_TRUE(qdd.allFinite());
  EXPECT_NEAR(((Js.transpose() * Js + 0.02 * 0.02 * Mat3::Identity()) * qdd - Js.transpose() * rhs).norm(), 0.0,
              1e-10);
}

}  // namespace
}  // namespace omnileap::wbc::test

#include <random>

#include "control/wbc/foot_terms.hpp"

namespace omnileap::wbc::test {
namespace {

// The closed-form foot terms must be the model's (an independent tree walk).
TEST(FootTerms, AgreeWithTheRigidBodyModel) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dyn::RobotModel m;
  FootTerms ft;
  for (int n = 0; n < 200; ++n) {
    dyn::RobotState s;
    s.orientation = Quat(Eigen::AngleAxisd(3.0 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    s.position = Vec3(u(rng), u(rng), u(rng));
    s.omega_body = 4.0 * Vec3(u(rng), u(rng), u(rng));
    s.v_body = 2.0 * Vec3(u(rng), u(rng), u(rng));
    for (int j = 0; j < kNumJoints; ++j) {
      s.q(j) = 1.5 * u(rng);
      s.qd(j) = 15.0 * u(rng);
    }
    const Mat3 R = s.orientation.toRotationMatrix();
    dyn::Mat3V J[kNumLegs];
    Vec3 a[kNumLegs], p[kNumLegs];
    ft.compute(s, R, J, a, p);
    for (int i = 0; i < kNumLegs; ++i) {
      dyn::Mat3V Jm;
      m.footJacobian(s, i, Jm);
      EXPECT_LT((J[i] - Jm).cwiseAbs().maxCoeff(), 1e-12) << "case " << n << " leg " << i;
      const Vec3 am = m.footBiasAcceleration(s, i);
      EXPECT_LT((a[i] - am).norm(), 1e-11 * std::max(1.0, am.norm())) << "case " << n << " leg " << i;
      EXPECT_LT((s.position + R * p[i] - m.footPositionWorld(s, i)).norm(), 1e-12) << "case " << n << " leg " << i;
    }
  }
}

// a_leg by central differences of the closed-form foot velocity J_leg(q) qd
// along q(t) = q + qd t (qdd = 0): d/dt (J qd) = a_leg.
TEST(FootTerms, LegBiasAccelerationIsTheDerivativeOfTheFootVelocity) {
  const kin::LegParams p = kin::legParams(1);
  const Vec3 q(0.3, -0.9, 1.4), qd(2.0, -3.0, 5.0);
  const double h = 1e-6;
  const Vec3 vp = kin::footJacobian(p, q + h * qd) * qd, vm = kin::footJacobian(p, q - h * qd) * qd;
  EXPECT_LT(((vp - vm) / (2 * h) - FootTerms::legBiasAcceleration(p, q, qd)).norm(), 1e-6);
}

}  // namespace
}  // namespace omnileap::wbc::test
