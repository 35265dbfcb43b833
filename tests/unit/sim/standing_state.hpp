// The sim tests' robot state: every leg at the configuration's stand joint
// angles, the trunk level at `height` (m, trunk origin above the ground),
// at rest.
#pragma once

#include "hil/sim/robot_simulator.hpp"

namespace omnileap::hil::testing {

inline dyn::RobotState standingState(double height) {
  dyn::RobotState s;
  for (int j = 0; j < kNumJoints; ++j) s.q[j] = config::kStandJoint[j % kJointsPerLeg];
  s.position = Vec3(0, 0, height);
  return s;
}

}  // namespace omnileap::hil::testing
