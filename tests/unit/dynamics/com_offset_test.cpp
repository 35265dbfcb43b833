// The VMC balances moments about config::kVmcExtra.com_offset_body, a number
// in the config: it must be where the robot's model puts the whole robot's
// centre of mass in the standing posture. A body moving at velocity v with
// no rotation and still joints has linear momentum m v and angular momentum
// about the body origin c x (m v), so two translations give c.
#include <gtest/gtest.h>

#include "control/dynamics/robot_model.hpp"
#include "omnileap_config.hpp"

using namespace omnileap;

TEST(ComOffset, VmcConfigIsTheModelsStandingCentreOfMass) {
  static const dyn::RobotModel model;
  dyn::RobotState s;  // body at the world origin, identity attitude
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int j = 0; j < kJointsPerLeg; ++j) s.q[kJointsPerLeg * leg + j] = config::kStandJoint[j];

  s.v_body = Vec3::UnitZ();
  const Vec6 hz = model.spatialMomentumWorld(s);  // [c x m e_z; m e_z] = [m c_y, -m c_x, 0; 0, 0, m]
  s.v_body = Vec3::UnitX();
  const Vec6 hx = model.spatialMomentumWorld(s);  // [0, m c_z, -m c_y; m, 0, 0]
  const double m = hz[5];
  ASSERT_NEAR(m, hx[3], 1e-12);
  ASSERT_NEAR(m, config::kRobot.body.mass + 4 * (config::kRobot.abad.mass + config::kRobot.hip.mass +
                                                 config::kRobot.knee.mass) + 12 * config::kRobot.rotor.mass,
              1e-9);
  const Vec3 c(-hz[1] / m, hz[0] / m, hx[1] / m);
  EXPECT_NEAR(-hx[2] / m, c.y(), 1e-12);  // the two translations agree on c_y

  const auto& cfg = config::kVmcExtra.com_offset_body;
  EXPECT_NEAR(cfg[0], c.x(), 1e-4) << "model CoM x " << c.x();
  EXPECT_NEAR(cfg[1], c.y(), 1e-4) << "model CoM y " << c.y();
  EXPECT_NEAR(cfg[2], c.z(), 1e-4) << "model CoM z " << c.z();
  // Left-right symmetric robot: on the sagittal plane.
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
}
