// Fixed-size Eigen aliases used across control/, drivers/, hil/ and firmware/.
// Nothing here ever allocates: every type has compile-time dimensions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omnileap_config.hpp"

namespace omnileap {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Quat = Eigen::Quaterniond;

using config::kJointsPerLeg;
using config::kNumJoints;
using config::kNumLegs;

inline Vec3 toVec3(const config::V3& v) { return Vec3(v.x, v.y, v.z); }
inline Mat3 toMat3(const config::M3& m) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m.m[i][j];
  return r;
}

// Skew-symmetric matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// True when every coefficient is finite (no NaN, no Inf).
template <typename Derived>
inline bool allFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace omnileap
