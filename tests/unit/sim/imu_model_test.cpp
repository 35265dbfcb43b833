// IMU synthesis alone (hil/sim/imu_model.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "hil/sim/imu_model.hpp"

using namespace omnileap;
using namespace omnileap::hil;

TEST(Imu, AtRestReadsPlusG) {
  ImuModel imu;
  const ImuSample s = imu.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR((s.accel - Vec3(0, 0, 9.81)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.gyro, Vec3::Zero());
}

TEST(Imu, RolledNinetyDegreesLeftSeesGravityOnBodyY) {
  // Rolled +90 deg about x: body y points up, so the support force does too.
  ImuModel imu;
  const Quat q(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
  const ImuSample s = imu.sample(q, Vec3(0.1, -0.2, 0.3), Vec3::Zero());
  EXPECT_NEAR((s.accel - Vec3(0, 9.81, 0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(s.orientation.coeffs() == q.coeffs());
  EXPECT_TRUE(s.gyro == Vec3(0.1, -0.2, 0.3));
}

TEST(Imu, FreeFallReadsZeroAndUpwardThrustAddsUp) {
  ImuModel imu;
  EXPECT_NEAR(imu.sample(Quat::Identity(), Vec3::Zero(), Vec3(0, 0, -9.81)).accel.norm(), 0.0, 1e-12);
  // Pitched 90 deg nose down (about +y), accelerating upward at 2 m/s^2:
  // specific force (0, 0, 11.81) world = body +x... R^T e_z for Ry(90) is (-1, 0, 0).
  const Quat q(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()));
  const Vec3 a = imu.sample(q, Vec3::Zero(), Vec3(0, 0, 2.0)).accel;
  EXPECT_NEAR((a - Vec3(-11.81, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(Imu, SequenceCountsAndResetRestarts) {
  ImuModel imu;
  EXPECT_EQ(imu.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero()).sequence, 0u);
  EXPECT_EQ(imu.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero()).sequence, 1u);
  imu.reset();
  EXPECT_EQ(imu.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero()).sequence, 0u);
}

TEST(Imu, NoiseHasItsStatisticsAndIsReproducible) {
  config::SimImuParams p = config::kSim.imu;
  p.gyro_noise_std = 0.01;
  p.accel_noise_std = 0.2;
  p.gyro_bias = {0.001, -0.002, 0.003};
  ImuModel a(p), b(p);
  const int n = 100000;
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const ImuSample sa = a.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero());
    const ImuSample sb = b.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero());
    ASSERT_TRUE(sa.gyro == sb.gyro && sa.accel == sb.accel) << "same seed must give the same noise";
    sum += sa.gyro;
    sum2 += (sa.accel - Vec3(0, 0, 9.81)).cwiseAbs2();
  }
  const Vec3 mean = sum / n;
  // Mean of n samples: bias +- 4 sigma / sqrt(n) = 1.3e-4.
  EXPECT_NEAR(mean.x(), 0.001, 1.3e-4);
  EXPECT_NEAR(mean.y(), -0.002, 1.3e-4);
  EXPECT_NEAR(mean.z(), 0.003, 1.3e-4);
  // Sample std within 2 % (its relative sd is 1 / sqrt(2n) = 0.22 %).
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::sqrt(sum2[k] / n), 0.2, 0.004);
  // Another seed gives another sequence.
  p.seed += 1;
  ImuModel c(p);
  a.reset();
  EXPECT_FALSE(a.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero()).gyro ==
               c.sample(Quat::Identity(), Vec3::Zero(), Vec3::Zero()).gyro);
}

TEST(Imu, NoiseIsOffByDefault) {
  ImuModel imu;
  for (int i = 0; i < 100; ++i) {
    const ImuSample s = imu.sample(Quat::Identity(), Vec3(1, 2, 3), Vec3::Zero());
    ASSERT_TRUE(s.gyro == Vec3(1, 2, 3));
    ASSERT_NEAR((s.accel - Vec3(0, 0, 9.81)).norm(), 0.0, 1e-12);
  }
}
