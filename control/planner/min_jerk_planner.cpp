// Closed-form minimum-jerk solve (Richter, Bry & Roy) for three quintic
// segments per axis with fixed end states and interior knot positions.
//
// Per axis the free knot derivatives are d_P = (v1, a1, v2, a2). With the
// segment jerk costs J_s = b_s^T H_s b_s (quintic_segment.hpp), the
// stationarity condition dJ/dd_P = 0 reads R_PP d_P = -R_PF d_F with
//   R_PP = [A1 B; B^T A2],  A1 = H1[va,va] + H2[va0,va0],  B = H2[va0,va1],
//                           A2 = H2[va1,va1] + H3[va0,va0]
// (va = rows/cols 4,5 = right-end v, a; va0 = rows 1,2 = left-end v, a).
// R_PP depends on the durations only, so it is factored once per plan (2x2
// blocks, Schur complement, explicit 2x2 inverses) and shared by the three
// axes; per axis the work is the right-hand side and four 2x2 products.
#include "control/planner/min_jerk_planner.hpp"

#include <cmath>

#include "control/planner/quintic_segment.hpp"
#include "control/planner/time_allocation.hpp"

namespace omnileap::plan {

namespace {

// Rows of a segment's Hessian H_mn = K_mn h^(e_m + e_n - 5) that the solve
// needs: those of the segment's own v, a at its left end (rows 1, 2) and
// right end (rows 4, 5). Written out with literal indices so that every
// entry is one multiply by a folded constant.
struct SegmentHessian {
  double lv[6], la[6], rv[6], ra[6];
};

void segmentHessian(double h, SegmentHessian& out) {
  constexpr auto& K = kUnitJerkHessian;
  const double i1 = 1.0 / h;  // h^-1
  const double i2 = i1 * i1;
  const double i3 = i2 * i1;
  const double i4 = i2 * i2;
  // Column powers for a v row (e_m = 1): h^-4, h^-3, h^-2, h^-4, h^-3, h^-2;
  // for an a row (e_m = 2): h^-3, h^-2, h^-1, h^-3, h^-2, h^-1.
  out.lv[0] = K[1][0] * i4; out.lv[1] = K[1][1] * i3; out.lv[2] = K[1][2] * i2;
  out.lv[3] = K[1][3] * i4; out.lv[4] = K[1][4] * i3; out.lv[5] = K[1][5] * i2;
  out.la[0] = K[2][0] * i3; out.la[1] = K[2][1] * i2; out.la[2] = K[2][2] * i1;
  out.la[3] = K[2][3] * i3; out.la[4] = K[2][4] * i2; out.la[5] = K[2][5] * i1;
  out.rv[0] = K[4][0] * i4; out.rv[1] = K[4][1] * i3; out.rv[2] = K[4][2] * i2;
  out.rv[3] = K[4][3] * i4; out.rv[4] = K[4][4] * i3; out.rv[5] = K[4][5] * i2;
  out.ra[0] = K[5][0] * i3; out.ra[1] = K[5][1] * i2; out.ra[2] = K[5][2] * i1;
  out.ra[3] = K[5][3] * i3; out.ra[4] = K[5][4] * i2; out.ra[5] = K[5][5] * i1;
}

// 2x2 matrix [[a, b], [c, d]].
struct M2 {
  double a, b, c, d;
};
inline M2 mul(const M2& x, const M2& y) {
  return {x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d, x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d};
}
inline M2 inv(const M2& x) {
  const double id = 1.0 / (x.a * x.d - x.b * x.c);
  return {x.d * id, -x.b * id, -x.c * id, x.a * id};
}
inline void apply(const M2& x, const double v[2], double out[2]) {
  out[0] = x.a * v[0] + x.b * v[1];
  out[1] = x.c * v[0] + x.d * v[1];
}

// Everything of the solve that depends on the durations only.
struct Factorization {
  double h[3];
  SegmentHessian seg[3];
  M2 a1_inv;   // A1^-1
  M2 bt;       // B^T
  M2 w;        // A1^-1 B
  M2 s_inv;    // (A2 - B^T A1^-1 B)^-1
};

void factor(const SegmentTimes& t, Factorization& f) {
  for (int s = 0; s < 3; ++s) {
    f.h[s] = t.T[s + 1] - t.T[s];
    segmentHessian(f.h[s], f.seg[s]);
  }
  const SegmentHessian& H1 = f.seg[0];
  const SegmentHessian& H2 = f.seg[1];
  const SegmentHessian& H3 = f.seg[2];
  const M2 a1{H1.rv[4] + H2.lv[1], H1.rv[5] + H2.lv[2], H1.ra[4] + H2.la[1], H1.ra[5] + H2.la[2]};
  const M2 b{H2.lv[4], H2.lv[5], H2.la[4], H2.la[5]};
  const M2 a2{H2.rv[4] + H3.lv[1], H2.rv[5] + H3.lv[2], H2.ra[4] + H3.la[1], H2.ra[5] + H3.la[2]};
  f.a1_inv = inv(a1);
  f.bt = {b.a, b.c, b.b, b.d};
  f.w = mul(f.a1_inv, b);
  const M2 btw = mul(f.bt, f.w);
  f.s_inv = inv({a2.a - btw.a, a2.b - btw.b, a2.c - btw.c, a2.d - btw.d});
}

// One axis. Positions are taken relative to p0 (so the solve does not lose
// digits to a large world offset) and p0 is added back to the constant term.
void solveAxis(const Factorization& f, double p0, double v0, double a0, double p1, double p2, double p3, double v3,
               double a3, double coeff[3][6]) {
  const SegmentHessian& H1 = f.seg[0];
  const SegmentHessian& H2 = f.seg[1];
  const SegmentHessian& H3 = f.seg[2];
  const double q1 = p1 - p0;
  const double q2 = p2 - p0;
  const double q3 = p3 - p0;
  // g = -R_PF d_F (the position columns 0 and 3 of each H: q_left, q_right).
  const double g1[2] = {
      -(H1.rv[1] * v0 + H1.rv[2] * a0 + H1.rv[3] * q1 + H2.lv[0] * q1 + H2.lv[3] * q2),
      -(H1.ra[1] * v0 + H1.ra[2] * a0 + H1.ra[3] * q1 + H2.la[0] * q1 + H2.la[3] * q2)};
  const double g2[2] = {
      -(H2.rv[0] * q1 + H2.rv[3] * q2 + H3.lv[0] * q2 + H3.lv[3] * q3 + H3.lv[4] * v3 + H3.lv[5] * a3),
      -(H2.ra[0] * q1 + H2.ra[3] * q2 + H3.la[0] * q2 + H3.la[3] * q3 + H3.la[4] * v3 + H3.la[5] * a3)};
  // x2 = S^-1 (g2 - B^T A1^-1 g1),  x1 = A1^-1 (g1 - B x2) = A1^-1 g1 - W x2.
  double y1[2], t[2], x1[2], x2[2], wx[2];
  apply(f.a1_inv, g1, y1);
  apply(f.bt, y1, t);
  const double r2[2] = {g2[0] - t[0], g2[1] - t[1]};
  apply(f.s_inv, r2, x2);
  apply(f.w, x2, wx);
  x1[0] = y1[0] - wx[0];
  x1[1] = y1[1] - wx[1];

  const double b1[6] = {0.0, v0, a0, q1, x1[0], x1[1]};
  const double b2[6] = {q1, x1[0], x1[1], q2, x2[0], x2[1]};
  const double b3[6] = {q2, x2[0], x2[1], q3, v3, a3};
  quinticFromBoundary(b1, f.h[0], coeff[0]);
  quinticFromBoundary(b2, f.h[1], coeff[1]);
  quinticFromBoundary(b3, f.h[2], coeff[2]);
  for (int s = 0; s < 3; ++s) coeff[s][0] += p0;
}

// |x| <= kMaxInputMagnitude per component; false for NaN and Inf too.
bool bounded3(const Vec3& v) {
  return std::fabs(v.x()) <= kMaxInputMagnitude && std::fabs(v.y()) <= kMaxInputMagnitude &&
         std::fabs(v.z()) <= kMaxInputMagnitude;
}

bool validTimes(const SegmentTimes& t) {
  // Written so that NaN fails every comparison.
  return t.T[0] == 0.0 && t.T[1] - t.T[0] >= kMinSegmentDuration && t.T[2] - t.T[1] >= kMinSegmentDuration &&
         t.T[3] - t.T[2] >= kMinSegmentDuration && t.T[3] <= kMaxPushDuration;
}

void hold(const Vec3& p0, const SegmentTimes& t, MinJerkTrajectory& out) {
  out.times = validTimes(t) ? t : kHoldTimes;
  for (int axis = 0; axis < 3; ++axis) {
    const double p = std::isfinite(p0[axis]) ? p0[axis] : 0.0;
    for (int s = 0; s < 3; ++s) {
      out.coeff[axis][s][0] = p;
      for (int k = 1; k < 6; ++k) out.coeff[axis][s][k] = 0.0;
    }
  }
}

}  // namespace

PlanStatus planWithTimes(const PlanRequest& r, const SegmentTimes& t, MinJerkTrajectory& out) {
  // With inputs and durations in these ranges no coefficient can overflow
  // (the largest factor is |x| / h^5 <= 1e6 * 1e20), so the output needs no check.
  if (!(validTimes(t) && bounded3(r.p0) && bounded3(r.v0) && bounded3(r.a0) && bounded3(r.p_end) &&
        bounded3(r.v_end) && bounded3(r.a_end))) {
    hold(r.p0, t, out);
    return PlanStatus::kBadInput;
  }
  Factorization f;
  factor(t, f);
  out.times = t;
  for (int axis = 0; axis < 3; ++axis) {
    double p1, p2;
    trapezoidKnots(r.p0[axis], r.v0[axis], r.p_end[axis], r.v_end[axis], f.h, &p1, &p2);
    solveAxis(f, r.p0[axis], r.v0[axis], r.a0[axis], p1, p2, r.p_end[axis], r.v_end[axis], r.a_end[axis],
              out.coeff[axis]);
  }
  return PlanStatus::kOk;
}

PlanStatus plan(const PlanRequest& r, const config::PlannerParams& params, MinJerkTrajectory& out) {
  return planWithTimes(r, allocateTimes(r, params), out);
}

void evaluate(const MinJerkTrajectory& traj, double t, TrajectorySample& out) {
  const double* T = traj.times.T;
  if (!(t > 0.0)) t = 0.0;  // also NaN
  if (t > T[3]) t = T[3];
  const int s = t < T[1] ? 0 : (t < T[2] ? 1 : 2);
  const double tau = t - T[s];
  for (int axis = 0; axis < 3; ++axis) {
    const double* c = traj.coeff[axis][s];
    out.p[axis] = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
    out.v[axis] = c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
    out.a[axis] = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
    out.jerk[axis] = 6.0 * c[3] + tau * (24.0 * c[4] + tau * 60.0 * c[5]);
  }
}

double jerkCost(const MinJerkTrajectory& traj) {
  double j = 0.0;
  for (int axis = 0; axis < 3; ++axis)
    for (int s = 0; s < 3; ++s) j += quinticJerkCost(traj.coeff[axis][s], traj.times.T[s + 1] - traj.times.T[s]);
  return j;
}

}  // namespace omnileap::plan
