// The two deviations from the paper's CoM law that the closed loop needs
// (README "Deviations"): the planner's acceleration fed forward, and the
// horizontal demand capped at a fraction of mu (g + a_z).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/vmc/vmc_test_util.hpp"

using namespace omnileap;
using namespace vmc_test;
using Vec2 = Eigen::Vector2d;

TEST(VmcDemandShaping, PlannerAccelerationIsFedForward) {
  // Zero tracking error: a_ref is exactly accel_feedforward * ref.a.
  vmc::VirtualModelController c;
  vmc::VmcInput in;
  for (int leg = 0; leg < 4; ++leg) {
    in.q.segment<3>(3 * leg) = Vec3(0.0, -0.8, 1.6);
    in.contact[leg] = true;
  }
  in.body.p = in.ref.p = Vec3(0, 0, 0.27);
  in.ref.a = Vec3(0.5, -0.3, 4.0);
  vmc::VmcOutput out;
  ASSERT_NE(c.compute(in, out), vmc::VmcStatus::kBadInput);
  EXPECT_LT((out.a_ref - config::kVmcExtra.accel_feedforward * in.ref.a).norm(), 1e-12);
}

TEST(VmcDemandShaping, HorizontalDemandNeverExceedsTheFrictionCap) {
  Rng rng(5);
  vmc::VirtualModelController c;
  int capped = 0;
  for (int k = 0; k < 2000; ++k) {
    vmc::VmcInput in = randomInput(rng);
    in.ref.p.head<2>() += Vec2(rng.uni(-0.1, 0.1), rng.uni(-0.1, 0.1));  // large horizontal errors
    vmc::VmcOutput out;
    if (c.compute(in, out) == vmc::VmcStatus::kBadInput) continue;
    const double support = std::max(0.0, out.a_ref.z() + config::kRobot.gravity);
    const double cap = config::kVmcExtra.horizontal_friction_fraction * config::kVmc.mu * support;
    const double h = out.a_ref.head<2>().norm();
    EXPECT_LE(h, cap + 1e-9);
    if (h > cap - 1e-9) ++capped;
    // The uncapped PD would have asked for more in these cases.
    const Vec3 pd = Vec3(config::kVmc.kp_p[0] * (in.ref.p.x() - in.body.p.x()) + config::kVmc.kd_p[0] * (in.ref.v.x() - in.body.v.x()),
                         config::kVmc.kp_p[1] * (in.ref.p.y() - in.body.p.y()) + config::kVmc.kd_p[1] * (in.ref.v.y() - in.body.v.y()), 0.0);
    if (pd.head<2>().norm() < cap) {
      EXPECT_NEAR(h, pd.head<2>().norm(), 1e-9);
    }
  }
  EXPECT_GT(capped, 100);  // the test exercised the cap
}
