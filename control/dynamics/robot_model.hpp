// Rigid-body model of the whole Mini Cheetah: floating trunk + 4 legs x
// (abad, hip, knee), built from config::kRobot (or from another robot's
// parameters: the simulator builds its plant from a perturbed copy).
//
// Generalized velocity v = [omega_body(3); v_body(3); qd(12)], both base
// parts in the BODY frame (v_body is the velocity of the body origin). The
// base part of v is exactly the trunk's spatial velocity in body coordinates
// and the base part of vdot is d/dt of those body-frame coordinates (the
// spatial acceleration, NOT the classical acceleration of the origin, which
// is vdot_lin + omega x v_body).
//
// Equation of motion:
//     H(q) vdot + c(q, v) = [0_6; tau] + sum_i J_i^T f_i
// f_i: world-frame force applied at foot i; the base rows of the
// generalized force are [moment about the body origin; force], body frame.
//
// Tree: link index k = 3 * leg + {0 abad, 1 hip, 2 knee}; parent of an abad
// link is the trunk, of a hip the abad, of a knee the hip. Every link frame
// is aligned with the body frame at q = 0, its origin on the joint axis.
// Rotors: their mass (and rotational inertia, spin axis along the joint
// axis) rides on the link that carries the motor; their spin inertia times
// gear ratio^2 is joint armature on the diagonal of H. The gyroscopic
// coupling between a spinning rotor and its carrier is neglected, which
// keeps the model a conservative Lagrangian system (energy and momentum
// laws hold exactly).
#pragma once

#include "interface/types.hpp"
#include "control/dynamics/leg_lanes.hpp"
#include "control/dynamics/spatial.hpp"

namespace omnileap::dyn {

inline constexpr int kNv = 18;  // generalized velocity: [omega_body(3); v_body(3); qd(12)]
inline constexpr int kNumLinks = kNumJoints;  // moving links besides the trunk
using VecV = Eigen::Matrix<double, kNv, 1>;
using MatV = Eigen::Matrix<double, kNv, kNv>;
using Mat3V = Eigen::Matrix<double, 3, kNv>;

struct RobotState {
  Quat orientation = Quat::Identity();  // world <- body
  Vec3 position = Vec3::Zero();         // body origin in the world
  Vec3 omega_body = Vec3::Zero();       // body angular velocity, body frame
  Vec3 v_body = Vec3::Zero();           // velocity of the body origin, BODY frame
  Vec12 q = Vec12::Zero(), qd = Vec12::Zero();
};

// One revolute joint + the link it moves.
struct LinkModel {
  int parent = -1;                 // -1: the trunk, else a link index
  Vec3 joint_location = Vec3::Zero();  // joint origin in the parent frame
  int axis_index = 0;              // joint axis = axis_sign * unit vector axis_index
  double axis_sign = 1.0;          //   (abad +x; hip, knee -y), link frame
  spatial::RigidInertia inertia;   // link (+ carried rotor) about the link origin
  Mat6 inertia_matrix = Mat6::Zero();  // the same as a 6x6 (precomputed for ABA)
  double armature = 0.0;           // reflected rotor inertia, kg m^2
};

// Per-state kinematics of the tree, shared by the algorithms.
struct TreeKinematics {
  spatial::Transform X_parent[kNumLinks];  // link <- parent
  Mat3 R_world[kNumLinks];                 // world <- link rotation
  Vec3 p_world[kNumLinks];                 // link origin in the world
  Mat3 R_body = Mat3::Identity();          // world <- body
};

class RobotModel {
 public:
  RobotModel();  // from config::kRobot
  explicit RobotModel(const config::Robot& robot);

  void massMatrix(const RobotState& s, MatV& H) const;  // CRBA (incl. armature)
  void biasForces(const RobotState& s, VecV& c) const;  // RNEA with vdot = 0: Coriolis/centrifugal + gravity
  void massMatrixAndBias(const RobotState& s, MatV& H, VecV& c) const;  // both, one cos/sin per joint
  void inverseDynamics(const RobotState& s, const VecV& vdot, VecV& gen_force) const;  // RNEA
  void footJacobian(const RobotState& s, int leg, Mat3V& J) const;  // world-frame foot velocity = J * v
  Vec3 footPositionWorld(const RobotState& s, int leg) const;
  void footPositionsWorld(const RobotState& s, Vec3 p[kNumLegs]) const;  // all four, one kinematics pass
  Vec3 footVelocityWorld(const RobotState& s, int leg) const;            // = J * v, without forming J
  Vec3 footBiasAcceleration(const RobotState& s, int leg) const;  // Jdot * v (world frame)
  double totalMass() const;
  Vec3 comWorld(const RobotState& s) const;
  double kineticEnergy(const RobotState& s) const;    // incl. armature
  double potentialEnergy(const RobotState& s) const;  // m g z of every body
  Vec6 spatialMomentumWorld(const RobotState& s) const;  // [angular about world origin; linear], world frame

  // ---- the tree, for other algorithms (hil/model ABA) ----
  const LinkModel& link(int k) const { return links_[k]; }
  const spatial::RigidInertia& baseInertia() const { return base_; }  // trunk + abad rotors, body frame
  const Mat6& baseInertiaMatrix() const { return base_matrix_; }
  Vec3 footOffset(int leg) const { return foot_offset_[leg]; }  // foot point in the knee-link frame
  double gravity() const { return gravity_; }
  void setGravity(double g) { gravity_ = g; }  // magnitude along -z_world (tests: 0 for free flight)
  // Joint motion subspace of link k in its own frame: [axis; 0].
  Vec6 motionSubspace(int k) const {
    Vec6 S = Vec6::Zero();
    S[links_[k].axis_index] = links_[k].axis_sign;
    return S;
  }
  // Joint transform link <- parent at joint angle q.
  spatial::Transform jointTransform(int k, double q) const;
  void kinematics(const RobotState& s, TreeKinematics& kin) const;
  // The legs as SIMD lanes (leg_lanes.hpp): level 0 abad, 1 hip, 2 knee;
  // legsUniform() false means the legs differ in topology and the
  // algorithms run link by link.
  bool legsUniform() const { return legs_uniform_; }
  const LegLevelModel& legLevel(int lv) const { return levels_[lv]; }
  // Gravity as the trunk's fictitious spatial acceleration in body coordinates:
  // [0; -R^T g_world] = [0; R^T (0, 0, g)] (Featherstone's base-acceleration trick).
  Vec6 gravityBaseAcceleration(const RobotState& s) const;

 private:
  LinkModel links_[kNumLinks];
  spatial::RigidInertia base_;
  Mat6 base_matrix_ = Mat6::Zero();
  Vec3 foot_offset_[kNumLegs];
  double gravity_ = 9.81;
  double total_mass_ = 0.0;
  LegLevelModel levels_[3];
  LegLanes foot_lanes_[3];
  bool legs_uniform_ = false;
};

// Knee link index of a leg.
inline constexpr int kneeLink(int leg) { return 3 * leg + 2; }

}  // namespace omnileap::dyn
