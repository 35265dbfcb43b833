// The body PD: SO(3) log round trips, hand-worked CoM and attitude cases,
// the restoring sign of the attitude term (closed-loop decay), and the
// desired wrench N = [m (a_ref - g_vec); R I_B wdot_ref].
// GCC 12 with -march=native (AVX-512) reports a false -Wmaybe-uninitialized
// inside Eigen's GEMV reduction for the dense 12x12 reference products.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <gtest/gtest.h>

#include "control/vmc/body_pd.hpp"
#include "control/vmc/so3_log.hpp"
#include "vmc_test_util.hpp"

using namespace omnileap;
using namespace omnileap::vmc;
using vmc_test::expSo3;

TEST(So3Log, HandWorkedQuarterTurnAboutZ) {
  Mat3 Rz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // +90 deg about z
  const Vec3 t = so3Log(Rz);
  EXPECT_NEAR(t.x(), 0.0, 1e-15);
  EXPECT_NEAR(t.y(), 0.0, 1e-15);
  EXPECT_NEAR(t.z(), M_PI / 2, 1e-15);
  EXPECT_EQ(so3Log(Mat3::Identity()), Vec3::Zero());
}

TEST(So3Log, InvertsExpFromTinyToNearlyPi) {
  vmc_test::Rng r(1);
  for (int k = 0; k < 20000; ++k) {
    Vec3 axis = r.vec(-1, 1).normalized();
    // log-uniform angles from 1e-12 up to pi - 1e-6
    const double a = (k % 2) ? std::pow(10.0, r.uni(-12, 0)) : r.uni(0.0, M_PI - 1e-6);
    const Vec3 theta = a * axis;
    const Vec3 back = so3Log(expSo3(theta));
    // Near pi the axis is only as good as the matrix's last bits (~1e-16 / (pi - a)).
    EXPECT_LT((back - theta).norm(), 1e-12 + 1e-15 / (M_PI - a)) << "angle " << a;
  }
}

TEST(BodyPd, CoMHandWorked) {
  const BodyPdGains k = bodyPdGains();
  // Table I: kp = 1070 on every axis, kd = (12, 12, 10).
  const Vec3 a = comAccelerationRef(k, Vec3(0.01, 0, 0.30), Vec3(0, 0.5, 1.0), Vec3(0, 0.02, 0.28),
                                    Vec3(0.1, 0, 0));
  EXPECT_NEAR(a.x(), 1070 * 0.01 + 12 * (-0.1), 1e-12);
  EXPECT_NEAR(a.y(), 1070 * -0.02 + 12 * 0.5, 1e-12);
  EXPECT_NEAR(a.z(), 1070 * 0.02 + 10 * 1.0, 1e-11);
}

TEST(BodyPd, SmallRollGivesRestoringAcceleration) {
  const BodyPdGains k = bodyPdGains();
  // Body rolled +0.05 rad about x relative to an upright reference: the
  // reference acceleration must roll it back (negative x), kp_w = 800.
  const Mat3 R = expSo3(Vec3(0.05, 0, 0));
  const Vec3 wd = attitudeAccelerationRef(k, Mat3::Identity(), Vec3::Zero(), R, Vec3::Zero());
  EXPECT_NEAR(wd.x(), -800 * 0.05, 1e-10);
  EXPECT_NEAR(wd.y(), 0.0, 1e-12);
  EXPECT_NEAR(wd.z(), 0.0, 1e-12);
  // Same for pitch and yaw, and about a tilted reference (the error is
  // relative, expressed in the body frame).
  const Mat3 Rr = expSo3(Vec3(0.1, -0.2, 0.3));
  const Vec3 th(0.0, -0.03, 0.02);
  const Vec3 wd2 = attitudeAccelerationRef(k, Rr, Vec3::Zero(), Rr * expSo3(th), Vec3::Zero());
  EXPECT_NEAR(wd2.y(), -800 * th.y(), 1e-10);
  EXPECT_NEAR(wd2.z(), -800 * th.z(), 1e-10);
}

TEST(BodyPd, AngularDampingAndReferenceRateTransport) {
  const BodyPdGains k = bodyPdGains();  // kd_w = (20, 10, 20)
  const Vec3 wd = attitudeAccelerationRef(k, Mat3::Identity(), Vec3::Zero(), Mat3::Identity(),
                                          Vec3(1.0, 2.0, -1.0));
  EXPECT_NEAR(wd.x(), -20.0, 1e-12);
  EXPECT_NEAR(wd.y(), -20.0, 1e-12);
  EXPECT_NEAR(wd.z(), 20.0, 1e-12);
  // Body yawed +0.1 from the reference, reference spinning about its own x at
  // 1 rad/s, body at rest: in the body frame that rate is Rz(-0.1) (1, 0, 0)
  // = (cos 0.1, -sin 0.1, 0); the P term adds -800 * 0.1 on z.
  const Vec3 wd2 = attitudeAccelerationRef(k, Mat3::Identity(), Vec3(1, 0, 0),
                                           expSo3(Vec3(0, 0, 0.1)), Vec3::Zero());
  EXPECT_NEAR(wd2.x(), 20 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(wd2.y(), -10 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(wd2.z(), -80.0, 1e-10);
}

TEST(BodyPd, AttitudeLoopDecaysFromFifteenDegrees) {
  // Integrate R' = R [w]x, w' = wdot_ref (the SRB with a perfect wrench) at
  // 1 kHz from a 15 deg tilt: the error must shrink and stay small.
  const BodyPdGains k = bodyPdGains();
  const Mat3 Rr = expSo3(Vec3(0.0, 0.0, 0.7));
  Mat3 R = Rr * expSo3(Vec3(0.2, -0.15, 0.1).normalized() * (15 * M_PI / 180));
  Vec3 w = Vec3::Zero();
  const double e0 = so3Log(Rr.transpose() * R).norm();
  const double dt = 1e-4;
  for (int n = 0; n < 10000; ++n) {  // 1 s
    const Vec3 wd = attitudeAccelerationRef(k, Rr, Vec3::Zero(), R, w);
    w += dt * wd;
    R = R * expSo3(dt * w);
  }
  // Slowest mode: kd 10 on y -> decay rate 5 /s -> e^-5 < 1% after 1 s.
  EXPECT_LT(so3Log(Rr.transpose() * R).norm(), 0.01 * e0);
}

TEST(BodyPd, WrenchAtRestIsWeightAndRotatesInertia) {
  const BodyPdGains k = bodyPdGains();
  const Vec6 N = desiredWrench(k, Mat3::Identity(), Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR(N[2], config::kSrb.mass * 9.81, 1e-12);  // 8.912 kg -> 87.43 N up
  EXPECT_NEAR(N.head<2>().norm() + N.tail<3>().norm(), 0.0, 1e-15);
  // Body yawed 90 deg: a body-x angular acceleration is a world-y one, and
  // the moment is I_xx (0.07) times it about world y.
  Mat3 Rz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Vec6 N2 = desiredWrench(k, Rz, Vec3(1, 2, 3), Vec3(10, 0, 0));
  EXPECT_NEAR(N2[0], config::kSrb.mass * 1, 1e-12);
  EXPECT_NEAR(N2[1], config::kSrb.mass * 2, 1e-12);
  EXPECT_NEAR(N2[2], config::kSrb.mass * (3 + 9.81), 1e-12);
  EXPECT_NEAR(N2[3], 0.0, 1e-15);
  EXPECT_NEAR(N2[4], 0.07 * 10, 1e-15);
  EXPECT_NEAR(N2[5], 0.0, 1e-15);
}
