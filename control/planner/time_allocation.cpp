// allocateTimes: push duration from the horizontal trapezoid ramps.
#include "control/planner/time_allocation.hpp"

#include <algorithm>
#include <cmath>

#include "control/planner/min_jerk_planner.hpp"

namespace omnileap::plan {

static_assert(config::kPlanner.a_xy_max <= config::kVmc.mu * config::kRobot.gravity,
              "planner: horizontal acceleration above what friction allows under body weight");

namespace {

bool finite3(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

SegmentTimes split(double total, const config::PlannerParams& params) {
  SegmentTimes t;
  t.T[0] = 0.0;
  t.T[1] = total * params.phase_fraction[0];
  t.T[2] = total * (params.phase_fraction[0] + params.phase_fraction[1]);
  t.T[3] = total;
  return t;
}

}  // namespace

SegmentTimes allocateTimes(const PlanRequest& r, const config::PlannerParams& params) {
  if (!(finite3(r.p0) && finite3(r.v0) && finite3(r.p_end) && finite3(r.v_end))) return split(params.t_max, params);
  const double f1 = params.phase_fraction[0];
  const double f2 = params.phase_fraction[1];
  const double f3 = params.phase_fraction[2];
  // With h_i = f_i T the cruise velocity is v_c = D / (c T) - (v0 f1 + ve f3) / (2 c).
  const double c = 0.5 * (f1 + f3) + f2;
  double total = params.t_min;
  if (params.a_xy_max > 0.0) {
    for (int axis = 0; axis < 2; ++axis) {
      const double d_over_c = (r.p_end[axis] - r.p0[axis]) / c;
      const double v0 = r.v0[axis];
      const double ve = r.v_end[axis];
      const double k = -(v0 * f1 + ve * f3) / (2.0 * c);
      // Ramp 1: |v_c - v0| <= a f1 T, i.e. |D/c + (k - v0) T| <= a f1 T^2.
      total = std::max(total, rampBoundDuration(d_over_c, k - v0, params.a_xy_max * f1));
      // Ramp 3: |v_end - v_c| <= a f3 T, i.e. |D/c + (k - ve) T| <= a f3 T^2.
      total = std::max(total, rampBoundDuration(d_over_c, k - ve, params.a_xy_max * f3));
    }
  }
  return split(std::min(total, params.t_max), params);
}

}  // namespace omnileap::plan
