// Flight phase: joint PD to a landing posture chosen for the jump direction.
//
// The landing posture puts each foot under its hip at the landing height,
// shifted along the take-off velocity (a Raibert-style placement: feet land
// ahead of where the body will be, so the landing impulse brakes the
// horizontal motion instead of tipping the body). Joint targets come from the
// leg IK; the motors run the PD at their own rate with zero feed-forward.
#pragma once

#include "control/common/robot_io.hpp"

namespace omnileap::flight {

struct LandingPosture {
  Vec12 q = Vec12::Zero();
  Vec3 foot_body[kNumLegs];
  bool reachable = true;   // every foot target inside the leg workspace
};

// v_body: take-off velocity expressed in the body frame.
LandingPosture landingPosture(const Vec3& v_body);

// The standing posture (config::kStandJoint on every leg).
Vec12 standingPosture();

// PD command towards the posture (gains from config::kFlight).
void flightCommand(const LandingPosture& posture, ActuatorCommand& out);

}  // namespace omnileap::flight
