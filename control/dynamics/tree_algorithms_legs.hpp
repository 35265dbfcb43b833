// Internal to control/dynamics: CRBA and RNEA with the four legs in SIMD
// lanes (tree_algorithms_legs.cpp), for models whose legsUniform().
#pragma once

#include "control/dynamics/robot_model.hpp"

namespace omnileap::dyn {

// E of every level from the joints' cos/sin (c[j], s[j] of joint j).
void legRotations(const RobotModel& m, const double* c, const double* s, lanes::Rot E[3]);
void crbaLegs(const RobotModel& m, const lanes::Rot E[3], MatV& H);
void rneaLegs(const RobotModel& m, const RobotState& s, const lanes::Rot E[3], const VecV& vdot, VecV& gen_force);

}  // namespace omnileap::dyn
