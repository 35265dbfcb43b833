// Minimum-jerk CoM trajectory of the push phase (paper Sec. III-A).
//
// Per world axis, three quintic segments on [T0,T1], [T1,T2], [T2,T3] from
// the current CoM state (p0, v0, a0) to the take-off state (p_end, v_end,
// a_end). The interior knot positions come from a trapezoidal velocity
// profile (time_allocation.hpp); the interior velocities and accelerations
// are the ones that minimise the integral of jerk^2 (closed form of Richter,
// Bry & Roy). All three axes share the segment times.
//
// No heap, no exceptions; every function is safe to call in the control loop.
#pragma once

#include <cstdint>

#include "linker-free-config/params/planner_params.hpp"
#include "interface/types.hpp"

namespace omnileap::plan {

// World frame, absolute values (m, m/s, m/s^2).
struct PlanRequest {
  Vec3 p0, v0, a0;
  Vec3 p_end, v_end, a_end;
};

// T[0] = 0 < T[1] < T[2] < T[3] = push duration (s, relative to plan start).
struct SegmentTimes {
  double T[4];
};

// coeff[axis][segment][power]: segment s is
//   sum_k coeff[axis][s][k] * tau^k,  tau = t - times.T[s] in [0, T[s+1] - T[s]].
struct MinJerkTrajectory {
  SegmentTimes times;
  double coeff[3][3][6];
};

struct TrajectorySample {
  Vec3 p, v, a, jerk;
};

enum class PlanStatus : uint8_t {
  kOk,
  kBadInput,  // NaN/Inf or bad times: trajectory set to hold p0
};

// What planWithTimes accepts (anything else is kBadInput): every request
// component within +-kMaxInputMagnitude (m, m/s, m/s^2; NaN/Inf fail), T[0] = 0,
// every segment at least kMinSegmentDuration long, T[3] <= kMaxPushDuration.
// These bounds keep every coefficient finite.
inline constexpr double kMaxInputMagnitude = 1e6;
inline constexpr double kMinSegmentDuration = 1e-4;  // s
inline constexpr double kMaxPushDuration = 1e3;      // s

// Push duration and its split into the three trapezoid phases: the shortest
// duration at which the horizontal trapezoid ramps stay within
// params.a_xy_max, clamped to [params.t_min, params.t_max]. Non-finite input
// gives the split of params.t_max.
SegmentTimes allocateTimes(const PlanRequest& r, const config::PlannerParams& params);

// Solves the minimum-jerk problem for given times. On kBadInput (request or
// times outside the accepted ranges above) `out` holds p0 (its non-finite
// components replaced by 0) with zero velocity, on `t` if those times are
// valid, else on kHoldTimes.
PlanStatus planWithTimes(const PlanRequest& r, const SegmentTimes& t, MinJerkTrajectory& out);

// allocateTimes + planWithTimes.
PlanStatus plan(const PlanRequest& r, const config::PlannerParams& params, MinJerkTrajectory& out);

// Position, velocity, acceleration and jerk at time t (s from plan start),
// t clamped to [0, T[3]] (NaN reads as 0). At a knot the later segment is used.
void evaluate(const MinJerkTrajectory& traj, double t, TrajectorySample& out);

// Sum over axes and segments of the integral of jerk^2 (analytic), m^2/s^5.
double jerkCost(const MinJerkTrajectory& traj);

// Times of the hold trajectory when the given times are unusable.
inline constexpr SegmentTimes kHoldTimes{{0.0, 0.1, 0.2, 0.3}};

}  // namespace omnileap::plan
