// The controller, driven through the C interface, stands on the MuJoCo
// plant: after 1 s in STAND the body is within a few mm of the config's
// stand height (config::kJump.stand_height) above the foot points, level, still, and
// only the feet touch the floor. Both the config's foot and a 2 cm sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "hil/closed_loop/closed_loop.hpp"
#include "tools/omnileap-mujoco/mujoco_plant.hpp"

using namespace omnileap;
using namespace omnileap::mjtool;

namespace {

void standFor1s(double foot_radius) {
  MjcfOptions o;
  o.foot_radius = foot_radius;
  static MujocoPlant p;
  std::string err;
  ASSERT_TRUE(p.load(robotMjcf(o), o.mu, err)) << err;
  p.resetStanding();
  alignas(64) static unsigned char storage[1 << 17];
  ASSERT_LE(omnileap_storage_size(), sizeof storage);
  omnileap_controller* c = omnileap_create(storage, sizeof storage);
  ASSERT_NE(c, nullptr);
  omnileap_sensors s;
  omnileap_command cmd;
  p.sensors(s);
  omnileap_reset(c, &s, 0.0, 0.0);
  bool body_contact = false;
  for (int i = 0; i < 1000; ++i) {
    p.sensors(s);
    ASSERT_EQ(omnileap_tick(c, &s, &cmd), OMNILEAP_PHASE_STAND) << "tick " << i;
    p.step(cmd, 1e-3);
    body_contact = body_contact || p.lastTick().body_contact;
  }
  ASSERT_FALSE(p.diverged());
  EXPECT_FALSE(body_contact);
  // STAND holds the body config stand_height above the foot points; the
  // sphere's centres are the foot points, r above the floor.
  const double want = config::kJump.stand_height + foot_radius;
  EXPECT_NEAR(p.position().z(), want, 3e-3) << "stand height above the floor";
  // STAND centres the body over its feet (in (0, -0.8, 1.6) they are 1 cm
  // behind the hips, so the body moves back by that much, no further).
  Vec3 centre = Vec3::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) centre += p.footCentreWorld(leg) / kNumLegs;
  EXPECT_LT((p.position() - centre).head<2>().norm(), 3e-3);
  const Vec3 rpy = hil::rollPitchYaw(p.orientation().toRotationMatrix());
  EXPECT_LT(std::abs(rpy.x()), 0.5 * M_PI / 180);
  EXPECT_LT(std::abs(rpy.y()), 0.5 * M_PI / 180);
  EXPECT_LT(p.velocityWorld().norm(), 0.01);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_TRUE(p.lastTick().foot_in_contact[leg]) << "leg " << leg;
    // A quarter of the weight per foot, roughly: every foot carries load.
    EXPECT_GT(p.lastTick().foot_force_world[leg].z(), 0.1 * configTotalMass() * 9.81 / 4) << "leg " << leg;
  }
  // The IMU at rest reads +g up in the body frame.
  p.sensors(s);
  EXPECT_NEAR(s.accel[2], config::kRobot.gravity, 0.05);
  EXPECT_NEAR(s.quat_wxyz[0], 1.0, 1e-4);
}

TEST(MujocoStand, ConfigFootStandsAtTheStandHeight) { standFor1s(MjcfOptions{}.foot_radius); }
TEST(MujocoStand, TwoCentimetreSphereStandsAtTheStandHeight) { standFor1s(0.02); }

}  // namespace
