// What the joint sensors say about each leg, in the body frame: the foot
// position, the foot velocity relative to the body, and the ground force on
// the foot estimated from the measured joint torques. Shared input of the
// Kalman estimator's measurement update and its touchdown confirmation.
#pragma once

#include "interface/robot_io.hpp"

namespace omnileap::est {

struct LegMeasurement {
  Vec3 foot_body = Vec3::Zero();      // foot in the body frame
  Vec3 foot_vel_body = Vec3::Zero();  // J qd: foot velocity w.r.t. the body, body axes
  Vec3 force_body = Vec3::Zero();     // ground force on the foot, body axes (0 near a singular pose)
};

// Fills out[leg] for the four legs from s.joints.
void measureLegs(const SensorData& s, LegMeasurement out[kNumLegs]);

}  // namespace omnileap::est
