// Structure-of-arrays pieces for running the four legs of the tree
// together: the legs have one topology (trunk -> abad -> hip -> knee, the
// same joint axes and signs, see robot_model.cpp), only their numbers
// differ, so one tree level of all four legs (all abads, all hips, all
// knees) is one pass over 4-wide SIMD lanes, lane i = leg i (FR, FL, RR, RL).
// Used by the lane CRBA/RNEA (tree_algorithms_legs.cpp) and the simulator's
// lane ABA (hil/model/articulated_body_legs.cpp).
#pragma once

#include "interface/types.hpp"
#include "control/dynamics/coordinate_axis_rotation.hpp"

namespace omnileap::dyn {

class RobotModel;

using LegLanes = Eigen::Array<double, 4, 1>;

namespace lanes {

using L = LegLanes;

struct V3 {  // a 3-vector per lane
  L x[3];
  L& operator[](int i) { return x[i]; }
  const L& operator[](int i) const { return x[i]; }
};
inline V3 operator+(const V3& a, const V3& b) { return {{a[0] + b[0], a[1] + b[1], a[2] + b[2]}}; }
inline V3 operator-(const V3& a, const V3& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
inline V3 operator*(const L& s, const V3& a) { return {{s * a[0], s * a[1], s * a[2]}}; }
inline V3 operator*(double s, const V3& a) { return {{s * a[0], s * a[1], s * a[2]}}; }
inline V3& operator+=(V3& a, const V3& b) {
  for (int i = 0; i < 3; ++i) a[i] += b[i];
  return a;
}
inline V3& operator-=(V3& a, const V3& b) {
  for (int i = 0; i < 3; ++i) a[i] -= b[i];
  return a;
}
inline V3 cross(const V3& a, const V3& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
inline L dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline V3 broadcast(const Vec3& x) { return {{L::Constant(x[0]), L::Constant(x[1]), L::Constant(x[2])}}; }
inline V3 lanesOf(const L (&x)[3]) { return {{x[0], x[1], x[2]}}; }
inline void setZero(V3& a) {
  for (auto& x : a.x) x.setZero();
}
// The four lanes of one component summed (the trunk collects its legs).
inline double laneSum(const L& x) { return (x[0] + x[1]) + (x[2] + x[3]); }

struct Mo {  // [w; v] (motion) or [n; f] (force) per lane
  V3 w, v;
};

// Symmetric 3x3 per lane as 6 entries: 00 11 22 01 02 12.
struct S6 {
  L d[6];
  static constexpr int index(int i, int l) { return i == l ? i : i + l + 2; }
  L& at(int i, int l) { return d[index(i, l)]; }
  const L& at(int i, int l) const { return d[index(i, l)]; }
};

// E = Rot(AX, th)^T, th = -axis_sign q: parent -> child coordinates.
struct Rot {
  L c, s;  // cos th, sin th
};

// Joint rotations about coordinate axis AX on lanes: the shared
// CoordinateAxisRotation (the link-by-link ABA uses the same on doubles)
// plus the motion/force transforms the lane algorithms need.
template <int AX>
struct Ax : CoordinateAxisRotation<AX> {
  using Base = CoordinateAxisRotation<AX>;
  using Base::J;
  using Base::K;
  using Base::toChild;
  using Base::toParent;
  // Force child -> parent (X^T f): [E^T n + r x (E^T f); E^T f].
  static Mo forceToParent(const Rot& e, const V3& r, const Mo& f) {
    const V3 ff = toParent(e, f.v);
    return {toParent(e, f.w) + cross(r, ff), ff};
  }
  // Motion parent -> child: [E w; E (v - r x w)].
  static Mo motionToChild(const Rot& e, const V3& r, const Mo& m) {
    return {toChild(e, m.w), toChild(e, m.v - cross(r, m.w))};
  }
  // x x (wj e_AX): zero on the axis.
  static V3 crossAxis(const V3& x, const L& wj) {
    V3 y;
    y[AX].setZero();
    y[J] = wj * x[K];
    y[K] = -wj * x[J];
    return y;
  }
};

}  // namespace lanes

// The constants of one tree level (0 abad, 1 hip, 2 knee) of the four legs.
struct LegLevelModel {
  int axis = 0;        // joint axis index in the link frame (same for every leg)
  double sign = 1.0;   // joint axis sign (same for every leg)
  LegLanes r[3];       // joint location in the parent frame
  LegLanes m, h[3];    // link mass and first moment m c (link frame)
  LegLanes I[6];       // rotational inertia about the link origin: 00 11 22 01 02 12
  LegLanes armature;   // reflected rotor inertia
};

// The three levels of m's legs (and the foot points in the knee frames);
// false when the legs do not share one topology (parents, axes, signs).
bool buildLegLevels(const RobotModel& m, LegLevelModel level[3], LegLanes foot[3]);

// Joint k of every leg as lanes: x[k], x[3 + k], x[6 + k], x[9 + k].
inline LegLanes gatherLevel(const double* x, int k) { return LegLanes(x[k], x[3 + k], x[6 + k], x[9 + k]); }

#define OMNILEAP_LANE_AXIS_DISPATCH(ax, call) \
  switch (ax) {                               \
    case 0: call(0); break;                   \
    case 1: call(1); break;                   \
    default: call(2); break;                  \
  }

}  // namespace omnileap::dyn
