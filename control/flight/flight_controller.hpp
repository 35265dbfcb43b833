// Flight phase: joint PD to a landing posture chosen for the jump direction.
//
// The landing posture puts each foot under its hip at the landing height,
// shifted along the take-off velocity (a Raibert-style placement: feet land
// ahead of where the body will be, so the landing impulse brakes the
// horizontal motion instead of tipping the body). Joint targets come from the
// leg IK; the motors run the PD at their own rate with zero feed-forward.
#pragma once

#include "interface/robot_io.hpp"

namespace omnileap::flight {

struct LandingPosture {
  Vec12 q = Vec12::Zero();
  Vec3 foot_body[kNumLegs];
  bool reachable = true;   // every foot target inside the leg workspace
};

// v_body: take-off velocity expressed in the body frame.
LandingPosture landingPosture(const Vec3& v_body);

// The same feet, placed level: each foot under its hip in the gravity-aligned
// frame of heading `yaw`, landing_height below the body origin, shifted by
// shift_world (horizontal, world frame), then expressed in the body frame of
// attitude R (world <- body). A body that pitches or rolls in flight thus
// still puts its feet where the landing needs them: in the body frame, the
// 2-4 deg nose-up pitch the built-in model has at touchdown
// (control/flight/README.md) moves feet 0.27 m below the body 0.9-1.9 cm
// forward, and the stance re-centring carries the body there.
LandingPosture levelLandingPosture(const Mat3& R, double yaw, const Vec3& shift_world);

// Raibert placement shift (horizontal, same frame as v): raibert_gain * v,
// capped at max_placement_shift.
Vec3 raibertShift(const Vec3& v);

// The standing posture (config::kStandJoint on every leg).
Vec12 standingPosture();

// PD command towards the posture (gains from config::kFlight).
void flightCommand(const LandingPosture& posture, ActuatorCommand& out);

}  // namespace omnileap::flight
