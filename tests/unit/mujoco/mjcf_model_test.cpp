// The generated MJCF against the robot configuration it comes from: parsed
// back by MuJoCo itself (mj_loadXML), its masses, armatures, foot spheres,
// joint frames and axes must be the config's.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <string>

#include "control/dynamics/robot_model.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "tools/omnileap-mujoco/mujoco_plant.hpp"

using namespace omnileap;
using namespace omnileap::mjtool;

namespace {

MujocoPlant& plantWith(const MjcfOptions& o) {
  static MujocoPlant p;
  std::string err;
  EXPECT_TRUE(p.load(robotMjcf(o), o.mu, err)) << err;
  return p;
}

TEST(MjcfModel, TotalMassIsTheConfigs) {
  MujocoPlant& p = plantWith(MjcfOptions{});
  const double expected = config::kRobot.body.mass +
                          4 * (config::kRobot.abad.mass + config::kRobot.hip.mass + config::kRobot.knee.mass) +
                          12 * config::kRobot.rotor.mass;
  EXPECT_NEAR(mj_getTotalmass(p.model()), expected, 1e-12);
  EXPECT_NEAR(mj_getTotalmass(p.model()), dyn::RobotModel().totalMass(), 1e-12);
}

TEST(MjcfModel, ArmatureIsRotorInertiaTimesGearSquared) {
  MujocoPlant& p = plantWith(MjcfOptions{});
  const mjModel* m = p.model();
  ASSERT_EQ(m->nv, 18);
  for (int j = 0; j < kNumJoints; ++j) {
    const int jid = mj_name2id(m, mjOBJ_JOINT, jointName(j).c_str());
    ASSERT_GE(jid, 0) << jointName(j);
    const double g = config::kRobot.actuator.gear_ratio[j % 3];
    EXPECT_NEAR(m->dof_armature[m->jnt_dofadr[jid]], config::kRobot.rotor.inertia_spin_z.m[2][2] * g * g, 1e-15)
        << jointName(j);
    EXPECT_NEAR(m->dof_damping[m->jnt_dofadr[jid]], config::kRobot.actuator.joint_damping, 1e-15);
    EXPECT_NEAR(m->dof_frictionloss[m->jnt_dofadr[jid]], config::kRobot.actuator.joint_dry_friction, 1e-15);
  }
  // A knee's armature by hand: 63e-6 kg m^2 x 9.33^2 (mini_cheetah).
  if (std::string(config::kConfigName) == "mini_cheetah") {
    EXPECT_NEAR(m->dof_armature[m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "FR_knee")]], 63e-6 * 9.33 * 9.33, 1e-15);
  }
}

TEST(MjcfModel, FootSphereRadius) {
  MjcfOptions o;
  EXPECT_DOUBLE_EQ(o.foot_radius, std::max(config::kRobot.leg.foot_radius, kMinFootRadius));
  o.foot_radius = 0.02;
  MujocoPlant& p = plantWith(o);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int g = mj_name2id(p.model(), mjOBJ_GEOM, footGeomName(leg).c_str());
    ASSERT_GE(g, 0);
    EXPECT_EQ(p.model()->geom_type[g], mjGEOM_SPHERE);
    EXPECT_DOUBLE_EQ(p.model()->geom_size[3 * g], 0.02);
  }
  EXPECT_DOUBLE_EQ(mjcfFootRadius(0.0), kMinFootRadius);
  EXPECT_DOUBLE_EQ(mjcfFootRadius(0.02), 0.02);
}

// The foot sphere centres sit where the controller's kinematics puts the
// foot points, for a non-trivial pose of every leg: same link lengths,
// offsets, mirroring and joint axes/signs.
TEST(MjcfModel, FootCentresMatchTheLegKinematics) {
  const MjcfOptions o;
  MujocoPlant& p = plantWith(o);
  mjData* d = mj_makeData(p.model());
  const double pose[3] = {0.3, -0.5, 1.2};
  for (int j = 0; j < kNumJoints; ++j) {
    const int jid = mj_name2id(p.model(), mjOBJ_JOINT, jointName(j).c_str());
    d->qpos[p.model()->jnt_qposadr[jid]] = pose[j % 3] * (j / 3 == 2 ? -1.0 : 1.0);
  }
  d->qpos[0] = d->qpos[1] = d->qpos[2] = 0.0;  // trunk at the origin, level
  mj_kinematics(p.model(), d);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Vec3 q;
    for (int k = 0; k < 3; ++k) q[k] = pose[k] * (leg == 2 ? -1.0 : 1.0);
    const Vec3 expect = kin::footInBody(leg, q);
    const int g = mj_name2id(p.model(), mjOBJ_GEOM, footGeomName(leg).c_str());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d->geom_xpos[3 * g + k], expect[k], 1e-12) << "leg " << leg << " axis " << k;
  }
  mj_deleteData(d);
}

// The composite CoM and inertia of the whole robot at the standing pose:
// MuJoCo's subtree CoM equals the built-in model's comWorld.
TEST(MjcfModel, StandingComMatchesTheBuiltInModel) {
  MujocoPlant& p = plantWith(MjcfOptions{});
  mjData* d = mj_makeData(p.model());
  dyn::RobotState s;
  for (int j = 0; j < kNumJoints; ++j) {
    s.q[j] = config::kStandJoint[j % 3] + 0.1 * (j % 5);
    const int jid = mj_name2id(p.model(), mjOBJ_JOINT, jointName(j).c_str());
    d->qpos[p.model()->jnt_qposadr[jid]] = s.q[j];
  }
  d->qpos[0] = d->qpos[1] = d->qpos[2] = 0.0;
  mj_kinematics(p.model(), d);
  mj_comPos(p.model(), d);
  const Vec3 com = dyn::RobotModel().comWorld(s);
  const int trunk = mj_name2id(p.model(), mjOBJ_BODY, "trunk");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(d->subtree_com[3 * trunk + k], com[k], 1e-12);
  mj_deleteData(d);
}

TEST(MjcfModel, StandHeightAboveFootPoints) {
  double lowest = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 q(config::kStandJoint[0], config::kStandJoint[1], config::kStandJoint[2]);
    lowest = std::min(lowest, kin::footInBody(leg, q).z());
  }
  EXPECT_NEAR(standHeightAboveFootPoints(), -lowest, 1e-12);
}

}  // namespace
