// The robot as MuJoCo MJCF, generated at run time from the build's robot
// configuration (config::kRobot), so the two physics engines share one source
// of truth for masses, inertias, link lengths, rotors and joint friction.
//
// Tree (the frames of control/dynamics/robot_model.hpp): a floating trunk
// with four legs x (abad about +x, hip about -y, knee about -y); every link
// frame is aligned with the trunk at q = 0, its origin on the joint axis; the
// foot point is knee_link below the knee. Right legs mirror the left-leg
// config values in y (products of inertia xy, yz change sign).
//  - Rotors: a jointless child body (mass + inertia, spin axis along the joint
//    axis) of the link that carries the motor, exactly where the built-in
//    model puts them; their spin inertia times gear ratio^2 is the joint's
//    armature.
//  - Joint friction: damping = actuator.joint_damping, frictionloss =
//    actuator.joint_dry_friction (MuJoCo's dry friction is a constraint, not
//    the built-in model's tanh smoothing).
//  - Foot: a sphere centred on the kinematic foot point. Its radius is
//    max(config foot_radius, kMinFootRadius): a config with point feet
//    (foot_radius = 0) gets a 2 mm sphere, MuJoCo has no point geoms.
//  - Contacts: feet, the trunk box (the built-in model's eight corners:
//    2 abad_x by 2 abad_y by 0.10 m) and small knee spheres collide with the
//    floor plane only; no self-collision. Floor friction mu on every contact
//    geom (MuJoCo takes the larger of the two geoms'), condim 3: a sphere
//    rolls freely and slides at mu.
//  - Motors: one <motor> per joint, gear 1, ctrl = joint torque clamped to
//    the configured joint torque limit; the torque-speed limit is applied by
//    the motor law (motor_law.hpp) before ctrl is written.
//  - Sensors: framequat, gyro and accelerometer at the "imu" site (the body
//    origin, trunk axes), jointpos and jointvel per joint, in joint order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "omnileap_config.hpp"

namespace omnileap::mjtool {

inline constexpr double kMinFootRadius = 0.002;  // m
inline constexpr double kKneeRadius = 0.01;      // m, body-contact detection only
inline constexpr double kTrunkHalfHeight = 0.05;  // m, as the built-in model's trunk box
inline const char* const kLegNames[4] = {"FR", "FL", "RR", "RL"};
inline const char* const kJointNames[3] = {"abad", "hip", "knee"};

struct MjcfOptions {
  double foot_radius = std::max(config::kRobot.leg.foot_radius, kMinFootRadius);  // m
  double mu = 0.6;             // floor friction (the built-in model's default, sim_params.hpp)
  double timestep = 0.5e-3;    // s, one physics step
  // Contact softness: MuJoCo's solref time constant (s) and damping ratio.
  // 5 ms keeps the standing feet within ~1 mm of the surface at 0.5 ms steps
  // (MuJoCo needs time constant >= 2 timesteps).
  double contact_timeconst = 0.005;
  double contact_dampratio = 1.0;
};

// The foot geom's radius for a config foot radius.
inline double mjcfFootRadius(double config_foot_radius) { return std::max(config_foot_radius, kMinFootRadius); }

// Joint armature: the rotor's spin inertia reflected through the gearbox.
inline double jointArmature(int joint_in_leg) {
  const double g = config::kRobot.actuator.gear_ratio[joint_in_leg];
  return config::kRobot.rotor.inertia_spin_z.m[2][2] * g * g;
}

// Whole-robot mass of the config: trunk + 4 legs + 12 rotors.
inline double configTotalMass() {
  const auto& r = config::kRobot;
  return r.body.mass + config::kNumLegs * (r.abad.mass + r.hip.mass + r.knee.mass) + config::kNumJoints * r.rotor.mass;
}

// Height of the body origin above the foot points when standing in
// config::kStandJoint on level ground (the foot sphere's centres).
inline double standHeightAboveFootPoints() {
  const auto& g = config::kRobot.leg;
  const double a = config::kStandJoint[1], b = config::kStandJoint[1] + config::kStandJoint[2];
  const double za = -g.hip_link * std::cos(a) - g.knee_link * std::cos(b);
  const double d = g.abad_link + g.knee_link_y_offset;
  const double c0 = std::cos(config::kStandJoint[0]), s0 = std::sin(config::kStandJoint[0]);
  return -(s0 * d + c0 * za) - g.abad_location.z;
}

namespace detail {

// The shortest of %.15g / %.17g that reads back as exactly v (the round-trip
// test compares masses to 1e-12), without a "-0".
inline std::string num(double v) {
  char b[40];
  v += 0.0;
  std::snprintf(b, sizeof b, "%.15g", v);
  if (std::strtod(b, nullptr) != v) std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
inline std::string vec(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

// <inertial> of a config link (left-leg values) mirrored to side (+1 left, -1 right).
inline std::string inertial(double mass, const config::V3& com, const config::M3& I, double side) {
  const auto& m = I.m;
  // fullinertia = "ixx iyy izz ixy ixz iyz"; mirroring y flips ixy and iyz.
  return "<inertial pos=\"" + vec(com.x, side * com.y, com.z) + "\" mass=\"" + num(mass) + "\" fullinertia=\"" +
         num(m[0][0]) + " " + num(m[1][1]) + " " + num(m[2][2]) + " " + num(side * m[0][1]) + " " + num(m[0][2]) +
         " " + num(side * m[1][2]) + "\"/>";
}

// A rotor body: spin axis along carrier axis `axis` (0 x, 1 y), at `pos`.
inline std::string rotor(const std::string& name, int axis, double x, double y, double z) {
  const auto& r = config::kRobot.rotor;
  const double spin = r.inertia_spin_z.m[2][2], across_a = r.inertia_spin_z.m[0][0], across_b = r.inertia_spin_z.m[1][1];
  // The rotor's own (x, y, z) go to the carrier's (axis+1, axis+2, axis)
  // (the permutation of robot_model.cpp's rotorInertia).
  double d[3];
  d[axis] = spin;
  d[(axis + 1) % 3] = across_a;
  d[(axis + 2) % 3] = across_b;
  return "<body name=\"" + name + "\" pos=\"" + vec(x, y, z) + "\"><inertial pos=\"0 0 0\" mass=\"" + num(r.mass) +
         "\" diaginertia=\"" + vec(d[0], d[1], d[2]) + "\"/></body>";
}

}  // namespace detail

inline std::string jointName(int j) {
  return std::string(kLegNames[j / config::kJointsPerLeg]) + "_" + kJointNames[j % config::kJointsPerLeg];
}
inline std::string footGeomName(int leg) { return std::string(kLegNames[leg]) + "_foot"; }

inline std::string robotMjcf(const MjcfOptions& o = MjcfOptions{}) {
  using detail::inertial;
  using detail::num;
  using detail::rotor;
  using detail::vec;
  const auto& R = config::kRobot;
  const auto& g = R.leg;
  const std::string contact = "contype=\"2\" conaffinity=\"1\" condim=\"3\" friction=\"" + num(o.mu) +
                              " 0 0\" solref=\"" + num(o.contact_timeconst) + " " + num(o.contact_dampratio) + "\"";
  const double stand_z = standHeightAboveFootPoints() + o.foot_radius;
  std::string s;
  s += "<mujoco model=\"omnileap " + std::string(R.name) + " (" + config::kConfigName + ")\">\n";
  s += "  <compiler angle=\"radian\"/>\n";
  s += "  <option timestep=\"" + num(o.timestep) + "\" gravity=\"0 0 " + num(-R.gravity) +
       "\" integrator=\"Euler\" cone=\"elliptic\"/>\n";
  s += "  <default><geom contype=\"0\" conaffinity=\"0\"/></default>\n";
  s += "  <worldbody>\n";
  s += "    <light pos=\"0 0 3\" dir=\"0 0 -1\"/>\n";
  s += "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" contype=\"1\" conaffinity=\"1\" condim=\"3\" friction=\"" +
       num(o.mu) + " 0 0\" solref=\"" + num(o.contact_timeconst) + " " + num(o.contact_dampratio) + "\"/>\n";
  s += "    <body name=\"trunk\" pos=\"0 0 " + num(stand_z) + "\">\n";
  s += "      <freejoint name=\"root\"/>\n";
  s += "      " + inertial(R.body.mass, R.body.com, R.body.inertia, 1.0) + "\n";
  s += "      <geom name=\"trunk\" type=\"box\" size=\"" + vec(g.abad_location.x, g.abad_location.y, kTrunkHalfHeight) +
       "\" " + contact + "/>\n";
  s += "      <site name=\"imu\" pos=\"0 0 0\"/>\n";
  for (int leg = 0; leg < config::kNumLegs; ++leg) {
    const double side = config::sideSign(leg), front = config::frontSign(leg);
    const std::string L = kLegNames[leg];
    const auto joint = [&](int k, const char* axis) {
      return "<joint name=\"" + jointName(3 * leg + k) + "\" axis=\"" + axis + "\" armature=\"" +
             num(jointArmature(k)) + "\" damping=\"" + num(R.actuator.joint_damping) + "\" frictionloss=\"" +
             num(R.actuator.joint_dry_friction) + "\"/>";
    };
    const auto& ar = R.rotor.abad_rotor_location;
    s += "      " + rotor(L + "_abad_rotor", 0, front * ar.x, side * ar.y, ar.z) + "\n";
    s += "      <body name=\"" + L + "_abad\" pos=\"" +
         vec(front * g.abad_location.x, side * g.abad_location.y, g.abad_location.z) + "\">\n";
    s += "        " + joint(0, "1 0 0") + "\n";
    s += "        " + inertial(R.abad.mass, R.abad.com, R.abad.inertia, side) + "\n";
    const auto& hr = R.rotor.hip_rotor_location;
    s += "        " + rotor(L + "_hip_rotor", 1, hr.x, side * hr.y, hr.z) + "\n";
    s += "        <body name=\"" + L + "_hip\" pos=\"" + vec(0.0, side * g.abad_link, 0.0) + "\">\n";
    s += "          " + joint(1, "0 -1 0") + "\n";
    s += "          " + inertial(R.hip.mass, R.hip.com, R.hip.inertia, side) + "\n";
    s += "          <geom type=\"capsule\" fromto=\"0 0 0 0 0 " + num(-g.hip_link) + "\" size=\"0.015\"/>\n";
    const auto& kr = R.rotor.knee_rotor_location;
    s += "          " + rotor(L + "_knee_rotor", 1, kr.x, side * kr.y, kr.z) + "\n";
    s += "          <body name=\"" + L + "_knee\" pos=\"" + vec(0.0, side * g.knee_link_y_offset, -g.hip_link) + "\">\n";
    s += "            " + joint(2, "0 -1 0") + "\n";
    s += "            " + inertial(R.knee.mass, R.knee.com, R.knee.inertia, side) + "\n";
    s += "            <geom name=\"" + L + "_knee\" type=\"sphere\" size=\"" + num(kKneeRadius) + "\" " + contact + "/>\n";
    s += "            <geom type=\"capsule\" fromto=\"0 0 0 0 0 " + num(-g.knee_link) + "\" size=\"0.008\"/>\n";
    s += "            <geom name=\"" + footGeomName(leg) + "\" type=\"sphere\" pos=\"0 0 " + num(-g.knee_link) +
         "\" size=\"" + num(o.foot_radius) + "\" " + contact + "/>\n";
    s += "          </body>\n        </body>\n      </body>\n";
  }
  s += "    </body>\n  </worldbody>\n";
  s += "  <actuator>\n";
  for (int j = 0; j < config::kNumJoints; ++j) {
    const double lim = R.limits.tau_max[j % config::kJointsPerLeg];
    s += "    <motor name=\"" + jointName(j) + "\" joint=\"" + jointName(j) + "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"" +
         num(-lim) + " " + num(lim) + "\"/>\n";
  }
  s += "  </actuator>\n  <sensor>\n";
  s += "    <framequat name=\"imu_quat\" objtype=\"site\" objname=\"imu\"/>\n";
  s += "    <gyro name=\"imu_gyro\" site=\"imu\"/>\n";
  s += "    <accelerometer name=\"imu_accel\" site=\"imu\"/>\n";
  for (int j = 0; j < config::kNumJoints; ++j) s += "    <jointpos name=\"q_" + jointName(j) + "\" joint=\"" + jointName(j) + "\"/>\n";
  for (int j = 0; j < config::kNumJoints; ++j) s += "    <jointvel name=\"qd_" + jointName(j) + "\" joint=\"" + jointName(j) + "\"/>\n";
  s += "  </sensor>\n</mujoco>\n";
  return s;
}

}  // namespace omnileap::mjtool
