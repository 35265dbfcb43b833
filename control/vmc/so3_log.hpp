// Logarithm of a rotation matrix: log(R)^vee, the rotation vector theta with
// R = Exp(theta) = exp([theta]x), |theta| in [0, pi].
#pragma once

#include "interface/types.hpp"

namespace omnileap::vmc {

// R must be a rotation (orthonormal, det +1); the result is finite for any
// rotation, including angles near pi (where the sign of the axis is the one
// Eigen's quaternion conversion picks).
Vec3 so3Log(const Mat3& R);

}  // namespace omnileap::vmc
