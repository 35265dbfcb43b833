#include "control/vmc/so3_log.hpp"

#include <cmath>

namespace omnileap::vmc {

Vec3 so3Log(const Mat3& R) {
  // Through the unit quaternion (w, v) = (cos(t/2), sin(t/2) n): Eigen's
  // conversion picks the best-conditioned branch of the trace formula, so
  // this stays accurate near 0 and near pi, where the matrix formula
  // theta = acos((tr R - 1) / 2) loses all its digits.
  Quat q(R);
  double w = q.w();
  Vec3 v = q.vec();
  if (w < 0.0) {  // same rotation; keeps the angle in [0, pi]
    w = -w;
    v = -v;
  }
  const double s = v.norm();  // sin(t/2)
  if (s < 1e-8) {
    // theta = 2 atan2(s, w) n ~= (2 / w) v, relative error s^2 / 3 < 1e-16.
    return (2.0 / w) * v;
  }
  return (2.0 * std::atan2(s, w) / s) * v;
}

}  // namespace omnileap::vmc
