// Types of the compile-time configuration. Plain constexpr aggregates (no
// Eigen: Eigen types are not constexpr); the control code converts them once.
//
// Conventions used by every value in linker-free-config/:
//  - SI units (m, kg, s, rad, N, N m).
//  - World frame: x forward, y left, z up; gravity (0, 0, -g).
//  - Body frame: origin at the centre of the four abad joints, axes as the
//    world frame at zero attitude.
//  - Legs in the order FR, FL, RR, RL (index 0..3); joints per leg abad, hip,
//    knee (index 0..2); joint index = 3 * leg + joint.
//  - Values of one side are given for a LEFT leg; a right leg mirrors y.
#pragma once

namespace omnileap::config {

// Every default below is built by a constexpr make*() function that sets
// each member by name, one per line (p.field = value;), never by position:
// reordering or inserting a member cannot move a value to another field.
// setAll fills a fixed-size array member; the number of values must match
// the array's length exactly (a short list would silently zero the rest).
template <class T, int N, class... A>
constexpr void setAll(T (&dst)[N], A... v) {
  static_assert(int(sizeof...(A)) == N, "setAll: one value per array element");
  const T src[N] = {T(v)...};
  for (int i = 0; i < N; ++i) dst[i] = src[i];
}

inline constexpr int kNumLegs = 4;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kNumJoints = kNumLegs * kJointsPerLeg;

enum LegIndex : int { kFR = 0, kFL = 1, kRR = 2, kRL = 3 };
enum JointIndex : int { kAbad = 0, kHip = 1, kKnee = 2 };

// +1 for a left leg (FL, RL), -1 for a right leg (FR, RR).
constexpr double sideSign(int leg) { return (leg == kFL || leg == kRL) ? 1.0 : -1.0; }
// +1 for a front leg (FR, FL), -1 for a rear leg.
constexpr double frontSign(int leg) { return (leg == kFR || leg == kFL) ? 1.0 : -1.0; }

struct V3 {
  double x, y, z;
};
struct M3 {
  double m[3][3];
};

// A rigid link: mass, centre of mass and rotational inertia about the CoM,
// both in the link's own frame (left-leg values).
struct LinkInertia {
  double mass;
  V3 com;
  M3 inertia;
};

struct LegGeometry {
  double abad_link;           // abad joint -> hip joint, lateral (m)
  double hip_link;            // hip -> knee (m)
  double knee_link;           // knee -> foot (m)
  double knee_link_y_offset;  // extra lateral offset of the lower leg (m)
  V3 abad_location;           // abad joint in the body frame, FL leg (+x, +y)
  double foot_radius;         // contact sphere of the foot (m)
};

struct RotorParams {
  double mass;
  M3 inertia_spin_z;  // about its own frame, spin axis z
  V3 abad_rotor_location;  // in body frame for the FL abad (mirrored like the joint)
  V3 hip_rotor_location;   // in the abad link frame
  V3 knee_rotor_location;  // in the hip link frame
};

struct Actuator {
  double gear_ratio[kJointsPerLeg];   // abad, hip, knee
  double motor_kt;                    // N m / A, "flux linkage * pole pairs"
  double motor_resistance;            // ohm
  double battery_voltage;             // V
  double motor_tau_max;               // N m at the motor (before the gearbox)
  double joint_damping;               // N m s / rad
  double joint_dry_friction;          // N m
};

struct JointLimits {
  double tau_max[kJointsPerLeg];   // |tau| limit per joint, N m (abad, hip, knee)
  double q_min[kJointsPerLeg];     // rad
  double q_max[kJointsPerLeg];     // rad
  double qd_max[kJointsPerLeg];    // rad/s
};

struct Robot {
  const char* name;
  LinkInertia body;   // the trunk alone
  LinkInertia abad;   // abad link (left leg)
  LinkInertia hip;    // upper leg (left leg)
  LinkInertia knee;   // lower leg (left leg)
  RotorParams rotor;
  LegGeometry leg;
  Actuator actuator;
  JointLimits limits;
  double gravity;     // m/s^2, magnitude
};

// The single-rigid-body model the VMC uses (paper, Sec. II-A).
struct SrbModel {
  double mass;          // whole robot, kg
  V3 inertia_diag;      // body frame, kg m^2
};

// Paper Table I, "Minimum Jerk": take-off state relative to the start state.
struct TakeoffRanges {
  V3 p_min, p_max;   // m
  V3 v_min, v_max;   // m/s
  V3 a_min, a_max;   // m/s^2
};

// Paper Table I, "VMC".
struct VmcParams {
  double mu;
  double Q_diag[6];       // wrench weights (force xyz, moment xyz)
  double R_diag[3];       // joint torque weights per leg (abad, hip, knee)
  double kp_p[3];         // CoM proportional gains
  double kd_p[3];         // CoM derivative gains
  double kp_w[3];         // attitude proportional gains
  double kd_w[3];         // attitude derivative gains
  double f_min;           // normal force bounds of a stance foot, N
  double f_max;
  double kcp[3];          // Cartesian foot gains
  double kcd[3];
};

// Mini Cheetah (Ben Katz) actuator CAN protocol: quantisation ranges. Boards
// differ (V ±45 is common), so these are configuration.
struct ActuatorProtocol {
  double p_min, p_max;     // rad
  double v_min, v_max;     // rad/s
  double kp_min, kp_max;   // N m / rad
  double kd_min, kd_max;   // N m s / rad
  double t_min, t_max;     // N m
  double vbus_min, vbus_max;  // V, 8-bit bus voltage byte of 7-byte replies
  unsigned master_id;      // reply ID
};

// One joint on the CAN buses.
struct JointCanMap {
  int bus;              // bus index 0..kNumBuses-1
  unsigned motor_id;    // CAN ID of the motor controller
  double direction;     // +1 or -1: joint = direction * motor / ratio_extra + offset
  double offset;        // rad, joint angle at motor zero
  double extra_ratio;   // output ratio between motor shaft reading and joint (1 when the motor reports the joint)
};

inline constexpr int kNumCanBuses = 4;

struct CanMap {
  JointCanMap joint[kNumJoints];
  const char* default_interfaces[kNumCanBuses];
};

}  // namespace omnileap::config
