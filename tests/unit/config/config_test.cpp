// The configuration: physical consistency of every inertia, the paper's
// Table I values verbatim, and which configuration this binary was built for
// (make test runs this group under two configurations).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>

#include "interface/types.hpp"

using namespace omnileap;

namespace {
void expectPhysical(const config::LinkInertia& l, const char* name) {
  const Mat3 I = toMat3(l.inertia);
  EXPECT_LT((I - I.transpose()).norm(), 1e-15) << name;
  Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  const Vec3 e = es.eigenvalues();
  EXPECT_GT(e.minCoeff(), 0.0) << name;
  // Triangle inequality of the principal moments: a real body has them.
  EXPECT_GE(e[0] + e[1], e[2]) << name;
  EXPECT_GE(e[1] + e[2], e[0]) << name;
  EXPECT_GE(e[0] + e[2], e[1]) << name;
  EXPECT_GT(l.mass, 0.0) << name;
}
}  // namespace

TEST(Config, EveryLinkInertiaIsPhysical) {
  expectPhysical(config::kRobot.body, "body");
  expectPhysical(config::kRobot.abad, "abad");
  expectPhysical(config::kRobot.hip, "hip");
  expectPhysical(config::kRobot.knee, "knee");
  config::LinkInertia rotor{config::kRobot.rotor.mass, {0, 0, 0}, config::kRobot.rotor.inertia_spin_z};
  expectPhysical(rotor, "rotor");
}

TEST(Config, TotalMassIsBodyLegsAndRotors) {
  // 3.3 + 4 (0.54 + 0.634 + 0.064) + 12 * 0.055 = 8.912 kg
  EXPECT_NEAR(config::kSrb.mass, 8.912, 1e-12);
}

TEST(Config, TableOneVerbatim) {
  // Yue et al., Table I.
  const auto& t = config::kTakeoff;
  EXPECT_EQ(t.p_max.x, 0.15);
  EXPECT_EQ(t.p_max.y, 0.10);
  EXPECT_EQ(t.p_max.z, 0.05);
  EXPECT_EQ(t.v_max.x, 0.30);
  EXPECT_EQ(t.v_max.y, 0.16);
  EXPECT_EQ(t.v_min.z, 1.5);
  EXPECT_EQ(t.v_max.z, 3.5);
  EXPECT_EQ(t.a_min.z, 10.0);
  EXPECT_EQ(t.a_max.z, 40.0);
  const auto& v = config::kVmc;
  EXPECT_EQ(v.mu, 0.5);
  const double Q[6] = {1, 1, 10, 20, 10, 25};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(v.Q_diag[i], Q[i]);
  EXPECT_EQ(v.R_diag[0], 5e-5);
  EXPECT_EQ(v.R_diag[1], 50e-5);
  EXPECT_EQ(v.R_diag[2], 2e-5);
  EXPECT_EQ(v.kp_p[2], 1070.0);
  EXPECT_EQ(v.kd_p[0], 12.0);
  EXPECT_EQ(v.kd_p[2], 10.0);
  EXPECT_EQ(v.kp_w[1], 800.0);
  EXPECT_EQ(v.kd_w[1], 10.0);
  EXPECT_EQ(v.f_min, 5.0);
  EXPECT_EQ(v.f_max, 250.0);
  EXPECT_EQ(v.kcp[0], 0.0);
  EXPECT_EQ(v.kcd[2], 15.0);
  EXPECT_EQ(config::kSrb.inertia_diag.x, 0.07);
  EXPECT_EQ(config::kSrb.inertia_diag.y, 0.26);
  EXPECT_EQ(config::kSrb.inertia_diag.z, 0.242);
}

TEST(Config, TorqueLimitsBelongToTheBuiltConfiguration) {
  const auto& lim = config::kRobot.limits.tau_max;
  if (std::strcmp(config::kConfigName, "mini_cheetah") == 0) {
    EXPECT_EQ(lim[0], 17.0);
    EXPECT_EQ(lim[1], 17.0);
    EXPECT_EQ(lim[2], 26.0);
  } else if (std::strcmp(config::kConfigName, "mini_cheetah_24nm") == 0) {
    EXPECT_EQ(lim[0], 24.0);
    EXPECT_EQ(lim[1], 24.0);
    EXPECT_EQ(lim[2], 26.0);
  } else {
    ADD_FAILURE() << "unknown configuration " << config::kConfigName;
  }
  // The actuator can deliver the configured limit through its gearbox.
  for (int j = 0; j < 3; ++j)
    EXPECT_LE(lim[j], config::kRobot.actuator.motor_tau_max * config::kRobot.actuator.gear_ratio[j] + 1e-9);
}
