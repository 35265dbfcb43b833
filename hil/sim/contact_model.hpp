// Penalty contact of one point with the flat ground z = 0 (the law of
// config::SimContactParams, see sim_params.hpp and hil/sim/README.md).
//
// Normal: a linear spring-damper on the depth, never pulling (fn >= 0).
// Tangential: a spring-damper anchored at the touchdown point, so a foot
// that is not pushed past mu * fn stands still (stiction) instead of
// creeping as with velocity-regularised friction. When the trial force
// exceeds mu * fn the force is capped there and the anchor is moved to
// where the spring alone gives the capped force: the point slides with
// |ft| = mu fn opposing the trial direction (Coulomb).
#pragma once

#include "interface/types.hpp"
#include "omnileap_config.hpp"

namespace omnileap::hil {

// Per-point memory of the tangential spring.
struct ContactPointState {
  bool in_contact = false;
  Vec3 anchor = Vec3::Zero();  // world, z = 0
};

struct ContactResult {
  Vec3 force = Vec3::Zero();   // world-frame force on the point
  bool in_contact = false;     // below the ground this step
  bool sliding = false;        // tangential force at the Coulomb cap
  double friction_margin = 0;  // mu fn - |ft| (N), >= 0; 0 when sliding or no contact
};

// p, v: world position and velocity of the point; radius: contact sphere
// radius (the point's lowest surface is at p.z - radius).
ContactResult groundContact(const config::SimContactParams& law, const Vec3& p, const Vec3& v,
                            double radius, ContactPointState& state);

}  // namespace omnileap::hil
