// Parameters of the planner module (types and Mini Cheetah defaults), in
// namespace omnileap::config. Owned by that module; see module_params.hpp.
#pragma once

#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

// Minimum-jerk CoM planner (paper Sec. III-A): time allocation of the push.
// The push is three segments = the three phases of a trapezoidal velocity
// profile (ramp, hold, ramp); see control/planner/README.md.
struct PlannerParams {
  // Share of the push duration taken by each segment (ramp, hold, ramp).
  // Each > 0, sum 1.
  double phase_fraction[3];
  // Push duration range, s. The paper's push lasts under 0.5 s (Sec. IV-B).
  double t_min;
  double t_max;
  // Per-axis horizontal acceleration allowed in the trapezoid's ramps, m/s^2.
  // Friction bounds it by mu * g with the feet loaded by body weight only
  // (during the push they carry more, so this is conservative); a fraction
  // of it leaves room for the quintic's overshoot of the trapezoid and for
  // the VMC's feedback on top of the plan.
  double a_xy_max;
};

// Chosen over 1e5 random Table I requests (control/planner/README.md): a
// longer first ramp and a shorter last one make the crouch before a high
// take-off velocity shallower; 0.2..0.4 s keeps the push under the paper's
// 0.5 s with room for the flight phase detection.
constexpr PlannerParams makePlanner() {
  PlannerParams p{};
  setAll(p.phase_fraction, 0.40, 0.30, 0.30);
  p.t_min = 0.20;
  p.t_max = 0.40;
  p.a_xy_max = 2.4;  // ~0.5 * mu * g (mu = 0.5): measured on the built-in model, see README "Deviations"
  return p;
}
inline constexpr PlannerParams kPlanner = makePlanner();

static_assert(kPlanner.phase_fraction[0] > 0.0 && kPlanner.phase_fraction[1] > 0.0 &&
                  kPlanner.phase_fraction[2] > 0.0,
              "planner: every phase needs a positive duration");
static_assert(kPlanner.phase_fraction[0] + kPlanner.phase_fraction[1] + kPlanner.phase_fraction[2] > 1.0 - 1e-12 &&
                  kPlanner.phase_fraction[0] + kPlanner.phase_fraction[1] + kPlanner.phase_fraction[2] < 1.0 + 1e-12,
              "planner: phase fractions must sum to 1");
static_assert(kPlanner.t_min > 0.0 && kPlanner.t_min <= kPlanner.t_max && kPlanner.t_max < 0.5,
              "planner: push duration range must be positive and under 0.5 s");
static_assert(kPlanner.a_xy_max > 0.0, "planner: horizontal acceleration limit must be positive");

}  // namespace omnileap::config
