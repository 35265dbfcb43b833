// Construction of the tree from a config::Robot (config::kRobot by
// default), tree kinematics, foot Jacobians and the energy/momentum
// functions. The recursive algorithms (CRBA, RNEA) live in
// tree_algorithms.cpp.
#include "control/dynamics/robot_model.hpp"

#include <cmath>

namespace omnileap::dyn {

namespace {

using spatial::RigidInertia;

// Left-leg values of config mirrored to a right leg: y -> -y, which flips the
// sign of the xy and yz products of inertia.
Vec3 mirrorY(const Vec3& v, double side) { return Vec3(v.x(), side * v.y(), v.z()); }
Mat3 mirrorY(const Mat3& I, double side) {
  const Eigen::DiagonalMatrix<double, 3> M(1.0, side, 1.0);
  return M * I * M;
}

RigidInertia linkInertia(const config::LinkInertia& li, double side) {
  return RigidInertia::fromCom(li.mass, mirrorY(toVec3(li.com), side), mirrorY(toMat3(li.inertia), side));
}

// A rotor whose spin axis (its own z) lies along unit axis `axis_index` of
// the carrier frame, its centre at `location` in that frame.
RigidInertia rotorInertia(const config::RotorParams& r, int axis_index, const Vec3& location) {
  const Mat3 Ispin = toMat3(r.inertia_spin_z);
  // Permutation taking the rotor's z to the carrier's axis_index.
  Mat3 P = Mat3::Zero();
  P(axis_index, 2) = 1.0;
  P((axis_index + 1) % 3, 0) = 1.0;
  P((axis_index + 2) % 3, 1) = 1.0;
  return RigidInertia::fromCom(r.mass, location, P * Ispin * P.transpose());
}

}  // namespace

RobotModel::RobotModel() : RobotModel(config::kRobot) {}

RobotModel::RobotModel(const config::Robot& R) {
  const auto& g = R.leg;
  gravity_ = R.gravity;
  const double spin = R.rotor.inertia_spin_z.m[2][2];

  base_ = RigidInertia::fromCom(R.body.mass, toVec3(R.body.com), toMat3(R.body.inertia));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double side = config::sideSign(leg), front = config::frontSign(leg);
    const Vec3 abad_rotor(front * R.rotor.abad_rotor_location.x, side * R.rotor.abad_rotor_location.y,
                          R.rotor.abad_rotor_location.z);
    base_ += rotorInertia(R.rotor, 0, abad_rotor);

    LinkModel& abad = links_[3 * leg + 0];
    abad.parent = -1;
    abad.joint_location = Vec3(front * g.abad_location.x, side * g.abad_location.y, g.abad_location.z);
    abad.axis_index = 0;
    abad.axis_sign = 1.0;
    abad.inertia = linkInertia(R.abad, side);
    abad.inertia += rotorInertia(R.rotor, 1, mirrorY(toVec3(R.rotor.hip_rotor_location), side));
    abad.armature = spin * R.actuator.gear_ratio[0] * R.actuator.gear_ratio[0];

    LinkModel& hip = links_[3 * leg + 1];
    hip.parent = 3 * leg + 0;
    hip.joint_location = Vec3(0.0, side * g.abad_link, 0.0);
    hip.axis_index = 1;
    hip.axis_sign = -1.0;
    hip.inertia = linkInertia(R.hip, side);
    hip.inertia += rotorInertia(R.rotor, 1, mirrorY(toVec3(R.rotor.knee_rotor_location), side));
    hip.armature = spin * R.actuator.gear_ratio[1] * R.actuator.gear_ratio[1];

    LinkModel& knee = links_[3 * leg + 2];
    knee.parent = 3 * leg + 1;
    knee.joint_location = Vec3(0.0, side * g.knee_link_y_offset, -g.hip_link);
    knee.axis_index = 1;
    knee.axis_sign = -1.0;
    knee.inertia = linkInertia(R.knee, side);
    knee.armature = spin * R.actuator.gear_ratio[2] * R.actuator.gear_ratio[2];

    foot_offset_[leg] = Vec3(0.0, 0.0, -g.knee_link);
  }
  total_mass_ = base_.m;
  for (const LinkModel& l : links_) total_mass_ += l.inertia.m;
  base_matrix_ = base_.matrix();
  for (LinkModel& l : links_) l.inertia_matrix = l.inertia.matrix();
  legs_uniform_ = buildLegLevels(*this, levels_, foot_lanes_);
}

spatial::Transform RobotModel::jointTransform(int k, double q) const {
  // E = Rot(a, q)^T = Rot(axis_index, -axis_sign * q).
  const LinkModel& l = links_[k];
  const double th = -l.axis_sign * q;
  const double c = std::cos(th), s = std::sin(th);
  spatial::Transform X;
  Mat3& E = X.E;
  switch (l.axis_index) {
    case 0: E << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: E << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: E << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  X.r = l.joint_location;
  return X;
}

void RobotModel::kinematics(const RobotState& s, TreeKinematics& kin) const {
  kin.R_body = s.orientation.toRotationMatrix();
  for (int k = 0; k < kNumLinks; ++k) {
    const LinkModel& l = links_[k];
    kin.X_parent[k] = jointTransform(k, s.q[k]);
    const Mat3& Rp = l.parent < 0 ? kin.R_body : kin.R_world[l.parent];
    const Vec3& pp = l.parent < 0 ? s.position : kin.p_world[l.parent];
    kin.R_world[k] = Rp * kin.X_parent[k].E.transpose();
    kin.p_world[k] = pp + Rp * l.joint_location;
  }
}

Vec6 RobotModel::gravityBaseAcceleration(const RobotState& s) const {
  return spatial::make6(Vec3::Zero(), s.orientation.conjugate() * Vec3(0.0, 0.0, gravity_));
}

Vec3 RobotModel::footPositionWorld(const RobotState& s, int leg) const {
  TreeKinematics kin;
  kinematics(s, kin);
  const int k = kneeLink(leg);
  return kin.p_world[k] + kin.R_world[k] * foot_offset_[leg];
}

void RobotModel::footPositionsWorld(const RobotState& s, Vec3 p[kNumLegs]) const {
  TreeKinematics kin;
  kinematics(s, kin);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int k = kneeLink(leg);
    p[leg] = kin.p_world[k] + kin.R_world[k] * foot_offset_[leg];
  }
}

Vec3 RobotModel::footVelocityWorld(const RobotState& s, int leg) const {
  // Spatial velocity down the leg's chain, then the foot point's velocity.
  Vec6 v = spatial::make6(s.omega_body, s.v_body);
  Mat3 R = s.orientation.toRotationMatrix();
  for (int k = 3 * leg; k <= kneeLink(leg); ++k) {
    const spatial::Transform X = jointTransform(k, s.q[k]);
    v = X.applyMotion(v) + motionSubspace(k) * s.qd[k];
    R = R * X.E.transpose();
  }
  return R * (v.tail<3>() + v.head<3>().cross(foot_offset_[leg]));
}

void RobotModel::footJacobian(const RobotState& s, int leg, Mat3V& J) const {
  TreeKinematics kin;
  kinematics(s, kin);
  const int kk = kneeLink(leg);
  const Vec3 p = kin.p_world[kk] + kin.R_world[kk] * foot_offset_[leg];
  J.setZero();
  // Base: v_foot = R (v_body + omega x p_b) = R v_body - skew(p - position) R omega.
  J.block<3, 3>(0, 0) = -skew(p - s.position) * kin.R_body;
  J.block<3, 3>(0, 3) = kin.R_body;
  for (int k = 3 * leg; k <= kk; ++k) {
    const Vec3 axis = kin.R_world[k].col(links_[k].axis_index) * links_[k].axis_sign;
    J.col(6 + k) = axis.cross(p - kin.p_world[k]);
  }
}

Vec3 RobotModel::footBiasAcceleration(const RobotState& s, int leg) const {
  // Velocities and vdot = 0 accelerations down the leg's chain; the foot's
  // classical acceleration is then a_lin + a_ang x r + w x (v_lin + w x r).
  TreeKinematics kin;
  kinematics(s, kin);
  Vec6 v = spatial::make6(s.omega_body, s.v_body);
  Vec6 a = Vec6::Zero();
  const int kk = kneeLink(leg);
  for (int k = 3 * leg; k <= kk; ++k) {
    const Vec6 vJ = motionSubspace(k) * s.qd[k];
    v = kin.X_parent[k].applyMotion(v) + vJ;
    a = kin.X_parent[k].applyMotion(a) + spatial::crossMotion(v, vJ);
  }
  const Vec3& r = foot_offset_[leg];
  const Vec3 w = v.head<3>();
  const Vec3 v_pt = v.tail<3>() + w.cross(r);
  const Vec3 acc = a.tail<3>() + a.head<3>().cross(r) + w.cross(v_pt);
  return kin.R_world[kk] * acc;
}

double RobotModel::totalMass() const { return total_mass_; }

Vec3 RobotModel::comWorld(const RobotState& s) const {
  TreeKinematics kin;
  kinematics(s, kin);
  Vec3 sum = base_.m * s.position + kin.R_body * base_.h;
  for (int k = 0; k < kNumLinks; ++k)
    sum += links_[k].inertia.m * kin.p_world[k] + kin.R_world[k] * links_[k].inertia.h;
  return sum / total_mass_;
}

double RobotModel::potentialEnergy(const RobotState& s) const {
  return total_mass_ * gravity_ * comWorld(s).z();
}

namespace {
// Spatial velocities of every link in its own frame.
void linkVelocities(const RobotModel& m, const RobotState& s, const TreeKinematics& kin, Vec6 v[kNumLinks]) {
  const Vec6 v0 = spatial::make6(s.omega_body, s.v_body);
  for (int k = 0; k < kNumLinks; ++k) {
    const int p = m.link(k).parent;
    v[k] = kin.X_parent[k].applyMotion(p < 0 ? v0 : v[p]) + m.motionSubspace(k) * s.qd[k];
  }
}
}  // namespace

double RobotModel::kineticEnergy(const RobotState& s) const {
  TreeKinematics kin;
  kinematics(s, kin);
  Vec6 v[kNumLinks];
  linkVelocities(*this, s, kin, v);
  const Vec6 v0 = spatial::make6(s.omega_body, s.v_body);
  double T = v0.dot(base_ * v0);
  for (int k = 0; k < kNumLinks; ++k) T += v[k].dot(links_[k].inertia * v[k]) + links_[k].armature * s.qd[k] * s.qd[k];
  return 0.5 * T;
}

Vec6 RobotModel::spatialMomentumWorld(const RobotState& s) const {
  // Each body's momentum [about its origin; linear] rotated into world axes
  // and shifted to the world origin: n_w = R n + p x (R l).
  TreeKinematics kin;
  kinematics(s, kin);
  Vec6 v[kNumLinks];
  linkVelocities(*this, s, kin, v);
  auto toWorld = [](const Mat3& R, const Vec3& p, const Vec6& h) {
    const Vec3 l = R * h.tail<3>();
    return spatial::make6(R * h.head<3>() + p.cross(l), l);
  };
  Vec6 h = toWorld(kin.R_body, s.position, base_ * spatial::make6(s.omega_body, s.v_body));
  for (int k = 0; k < kNumLinks; ++k) h += toWorld(kin.R_world[k], kin.p_world[k], links_[k].inertia * v[k]);
  return h;
}

}  // namespace omnileap::dyn
