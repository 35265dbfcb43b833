// An omnidirectional jump command (direction, distance, optional yaw) and its
// mapping into the take-off state of Table I.
//
// The landing displacement of a jump is the push displacement plus the
// ballistic flight plus the re-centring after touchdown:
// d = |p_xy| + |v_xy| (t_f + k_r) along the direction u, with t_f = 2 v_z / g
// (take-off and touch-down at the same body height) and k_r the flight
// phase's Raibert gain (the feet land k_r v ahead of the body, and the
// stance brings the body to rest over them). Table
// I's box limits p_xy and v_xy per axis, so along u the push can move at most
// p_max(u) = min(0.15 / |u_x|, 0.10 / |u_y|) and the take-off speed is at most
// v_max(u) = min(0.30 / |u_x|, 0.16 / |u_y|). The command is split in the
// ratio of those maxima (p = a d, |v| t_f = (1 - a) d, a = p_max / reach), so
// both stay inside the box for every reachable d; a longer command is clamped
// to the reach and flagged. Yaw is split the same way between the push and a
// take-off yaw rate carried through the flight.
#pragma once

#include <cstddef>

#include "interface/types.hpp"

namespace omnileap::jump {

struct JumpCommand {
  double direction_rad = 0.0;  // 0 = forward (+x), pi/2 = left (+y), body frame at the start
  double distance_m = 0.0;     // horizontal landing displacement
  double yaw_rad = 0.0;        // body yaw change at landing
};

struct TakeoffTarget {
  Vec3 dp = Vec3::Zero();      // push displacement (body frame at the start), m
  Vec3 v = Vec3::Zero();       // take-off velocity (body frame at the start), m/s
  Vec3 a = Vec3::Zero();       // take-off acceleration, m/s^2
  double push_yaw = 0.0;       // rad turned during the push
  double takeoff_yaw_rate = 0.0;  // rad/s at take-off
  Vec3 landing = Vec3::Zero(); // horizontal landing displacement (body frame at the start), m
  double flight_time = 0.0;    // predicted, s
  double reach_m = 0.0;        // furthest landing distance in this direction
  double max_yaw = 0.0;        // furthest yaw
  bool clamped = false;        // distance or yaw had to be reduced
  bool valid = false;          // false for NaN/Inf or negative distance
};

// Furthest landing distance along a direction with the given take-off v_z.
double reachAlong(double direction_rad, double takeoff_vz);

TakeoffTarget mapJumpCommand(const JumpCommand& cmd);

// The one check of a jump command where it enters from a person (the
// omnileap-sim options, omnileap-fw's --program): every number finite, the
// direction within +-360 deg, 0 <= distance <= the reach in that direction
// (reachAlong at the configured take-off v_z), |yaw| <= the reachable yaw.
// mapJumpCommand clamps what is beyond the reach (the controller must never
// act on a bad value); a typed command is refused instead, with the reason
// (degrees and metres, the value and the limit) written into why.
inline constexpr size_t kJumpCheckCap = 160;
bool validateJumpCommand(const JumpCommand& cmd, char* why, size_t cap);

}  // namespace omnileap::jump
