// Parameters of the vmc_extra module (types and Mini Cheetah defaults), in
// namespace omnileap::config. Owned by that module; see module_params.hpp.
//
// These are the virtual model controller's numbers that Table I does not give
// (Table I itself is config::kVmc): input sanity limits and QP tolerances.
#pragma once

#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

struct VmcExtraParams {
  // Max |(R^T R - I)_ij| for the body and reference attitudes. Anything larger
  // is not a rotation (e.g. an unnormalised quaternion): the tick is rejected
  // with VmcStatus::kBadInput rather than tracking a meaningless error.
  double rotation_tolerance;
  // Max violation (N) of a friction-pyramid or normal-force row that a QP
  // answer may show before it is treated as a failed solve (fallback). A
  // correct active-set answer is ~1e-12 off; the accepted answer is then
  // clipped exactly into the cone.
  double qp_feasibility_tolerance;
  // Iteration bound given to the QP solver (0: the solver's default).
  int qp_max_iterations;
  // The CoM PD's horizontal acceleration demand is capped at this fraction
  // of mu (g + a_z): the feet cannot push the single rigid body sideways
  // harder than friction allows, and an unreachable force demand makes the
  // QP give up the moment rows (Q weighs them against the forces), so the
  // attitude runs away during sideways pushes. 1e9 disables the cap.
  double horizontal_friction_fraction;
  // Share of the planner's acceleration fed forward into a_ref. The paper
  // uses none (0); see README "Deviations" for what the built-in model shows.
  double accel_feedforward;
  // The whole robot's centre of mass in the body frame (m), standing. The
  // body origin (the centre of the abad joints) is what the planner and the
  // CoM PD track, but the GRF QP balances moments about this point: the legs
  // put the true CoM 7 mm behind and 9 mm below the origin, and balancing
  // ~300 N of push about the origin instead pitched every jump nose-up
  // (README "Deviations"). tests/unit/dynamics checks it against the model.
  // {0, 0, 0} is the paper's single rigid body at the origin.
  double com_offset_body[3];
  // Attitude PD gains the controller uses in place of Table I's kp_w, kd_w
  // (config::kVmc keeps Table I's 800 / (20, 10, 20); setting these to those
  // values restores the paper). Table I's attitude loop has a damping ratio
  // of 0.18-0.35: on randomised robots (friction below the QP's mu, feet that
  // unload in a sideways push, CoM offsets) the body left the ground turning
  // at 1-2 rad/s and landed pitched or rolled beyond 15 deg in 6 % of jumps.
  // kp 1600, kd 80 (damping ratio 1.0, 40 rad/s) stop the turning during the
  // push (README "Deviations", docs/jump-accuracy.md).
  double attitude_kp_w[3];
  double attitude_kd_w[3];
};

constexpr VmcExtraParams makeVmcExtra() {
  VmcExtraParams p{};
  p.rotation_tolerance = 1e-3;
  p.qp_feasibility_tolerance = 1e-6;
  p.qp_max_iterations = 0;
  p.horizontal_friction_fraction = 0.9;
  p.accel_feedforward = 1.0;
  setAll(p.com_offset_body, -0.007132, 0.0, -0.009369);
  setAll(p.attitude_kp_w, 1600.0, 1600.0, 1600.0);
  setAll(p.attitude_kd_w, 80.0, 80.0, 80.0);
  return p;
}
inline constexpr VmcExtraParams kVmcExtra = makeVmcExtra();

}  // namespace omnileap::config
