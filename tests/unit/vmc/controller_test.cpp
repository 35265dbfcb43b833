// The whole controller: torque = -J^T R^T f (+ the Cartesian PD, hand-worked
// cases), KKT of the QP it solved, cone on random states, swing feet, flight,
// NaN/Inf and non-rotation inputs, the fallback path, and a closed SRB loop.
// GCC 12 with -march=native (AVX-512) reports a false -Wmaybe-uninitialized
// inside Eigen's GEMV reduction for the dense 12x12 reference products.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <gtest/gtest.h>

#include <cmath>

#include <limits>
#include <vector>

#include "control/vmc/so3_log.hpp"
#include "control/vmc/virtual_model_controller.hpp"
#include "vmc_test_util.hpp"

using namespace omnileap;
using namespace omnileap::vmc;
using vmc_test::Rng;

namespace {

config::VmcParams withCartesian(double kcp, double kcd) {
  config::VmcParams v = config::kVmc;
  for (int k = 0; k < 3; ++k) {
    v.kcp[k] = kcp;
    v.kcd[k] = kcd;
  }
  return v;
}

VmcInput standing() {
  VmcInput in;
  in.body.p = Vec3(0, 0, 0.28);
  in.ref.p = in.body.p;
  for (int i = 0; i < 4; ++i) in.q.segment<3>(3 * i) = Vec3(0, -0.8, 1.6);
  return in;
}

}  // namespace

TEST(Vmc, TorqueIsMinusJacobianTransposeOfBodyForce) {
  // With kcp = kcd = 0 the torque is exactly the feed-forward -Jc^T R^T f,
  // Jc the Jacobian of the shank's material point at the foot sphere's
  // contact (kin::footContactPoint; = J for point feet), on random states
  // and contact patterns.
  VirtualModelController vmc(withCartesian(0, 0), config::kSrb);
  Rng rng(2);
  for (int k = 0; k < 2000; ++k) {
    const VmcInput in = vmc_test::randomInput(rng, 0.75);
    VmcOutput out;
    ASSERT_NE(vmc.compute(in, out), VmcStatus::kBadInput);
    for (int i = 0; i < 4; ++i) {
      const Vec3 q = vmc_test::legQ(in.q, i);
      Vec3 p_leg, c;
      Mat3 J, Jc;
      kin::footPositionAndJacobian(kin::legParams(i), q, p_leg, J);
      kin::footContactPoint(kin::legParams(i).abad_location + p_leg, J, std::cos(q[0]), std::sin(q[0]), in.body.R,
                            config::kRobot.leg.foot_radius, c, Jc);
      const Vec3 expect = -Jc.transpose() * (in.body.R.transpose() * out.f_world.segment<3>(3 * i));
      EXPECT_LT((out.tau.segment<3>(3 * i) - expect).norm(), 1e-12 * (1 + expect.norm()));
      EXPECT_EQ(out.tau_ff.segment<3>(3 * i), out.tau.segment<3>(3 * i));
    }
  }
}

TEST(Vmc, StandingGravityLegTorqueSign) {
  // Level standing, zero error: each foot carries ~m g / 4 up. Worked by
  // hand at q = (0, -0.8, 1.6), abad 0: the knee column of J is
  // (l3 cos(q_h + q_k), 0, l3 sin(q_h + q_k)) = l3 (cos 0.8, 0, sin 0.8), so
  // tau_knee = -(fx l3 cos 0.8 + fz l3 sin 0.8), negative for a vertical
  // load: the knee extends against the body's weight.
  VirtualModelController vmc(withCartesian(0, 0), config::kSrb);
  VmcInput in = standing();
  VmcOutput out;
  ASSERT_EQ(vmc.compute(in, out), VmcStatus::kOk);
  const double l3 = config::kRobot.leg.knee_link;
  for (int i = 0; i < 4; ++i) {
    const Vec3 f = out.f_world.segment<3>(3 * i);
    EXPECT_GT(f.z(), 15.0);
    const double knee_from_fz = -f.z() * l3 * std::sin(0.8);
    // dx/dq_knee of the contact's material point: l3 cos(q_h + q_k) plus the
    // foot radius (the contact is r below the foot point, on the shank).
    const double knee_from_fx = -f.x() * (l3 * std::cos(0.8) + config::kRobot.leg.foot_radius);
    EXPECT_NEAR(out.tau[3 * i + 2], knee_from_fz + knee_from_fx, 1e-9);
    EXPECT_LT(out.tau[3 * i + 2], 0.0);
  }
  EXPECT_NEAR(out.wrench_desired[2], config::kSrb.mass * 9.81, 1e-9);
}

TEST(Vmc, CartesianDampingHandWorked) {
  // One stance foot at q = (0, 0, pi/2): foot at (l3, d, -l2) from its abad
  // joint, J = [0 l2 0; l2 0 0; d l3 l3] (columns abad, hip, knee; from
  // d(foot)/dq worked out by hand). Body moving forward at 0.1 m/s, legs
  // still: the foot slips forward at 0.1 relative to the ground, the
  // damper pushes it back with F = 15 * (-0.1) on x, i.e. tau = J^T F =
  // (0, -1.5 l2, 0): a negative hip torque swings the foot backwards.
  const double kcd = 15.0;
  VirtualModelController vmc(withCartesian(0, kcd), config::kSrb);
  VmcInput in = standing();
  in.q.segment<3>(0) = Vec3(0, 0, M_PI / 2);
  in.body.v = Vec3(0.1, 0, 0);
  in.ref.v = in.body.v;
  for (int i = 1; i < 4; ++i) in.contact[i] = true;
  VmcOutput out;
  ASSERT_NE(vmc.compute(in, out), VmcStatus::kBadInput);
  const double l2 = config::kRobot.leg.hip_link;
  const Vec3 pd = out.tau.segment<3>(0) - out.tau_ff.segment<3>(0);
  EXPECT_NEAR(pd[0], 0.0, 1e-12);
  EXPECT_NEAR(pd[1], -1.5 * l2, 1e-12);
  EXPECT_NEAR(pd[2], 0.0, 1e-12);

  // Yawing at 1 rad/s instead: a world-fixed point at body p = (px, py, pz)
  // moves in the body frame at -(w x p) = (py, -px, 0); foot still -> F =
  // 15 (py, -px, 0).
  VirtualModelController vmc2(withCartesian(0, kcd), config::kSrb);
  in.body.v.setZero();
  in.body.omega_body = Vec3(0, 0, 1);
  ASSERT_NE(vmc2.compute(in, out), VmcStatus::kBadInput);
  const auto& G = config::kRobot.leg;
  const double px = G.abad_location.x + G.knee_link;
  const double py = -(G.abad_location.y + G.abad_link + G.knee_link_y_offset);  // FR: right side
  const double d = py - (-G.abad_location.y);
  Mat3 J;
  J << 0, l2, 0, l2, 0, 0, d, G.knee_link, G.knee_link;
  const Vec3 F(kcd * py, -kcd * px, 0);
  const Vec3 pd2 = out.tau.segment<3>(0) - out.tau_ff.segment<3>(0);
  EXPECT_LT((pd2 - J.transpose() * F).norm(), 1e-12);
}

TEST(Vmc, StanceFootMovingWithTheGroundIsNotDamped) {
  // If the legs move so that each foot stays fixed in the world (qd solves
  // J qd = pdot_ref), the damper adds nothing: tau == tau_ff.
  VirtualModelController vmc(withCartesian(0, 15.0), config::kSrb);
  Rng rng(4);
  for (int k = 0; k < 200; ++k) {
    VmcInput in = vmc_test::randomInput(rng);
    for (int i = 0; i < 4; ++i) {
      const Vec3 q = vmc_test::legQ(in.q, i);
      const Vec3 p = kin::footInBody(i, q);
      const Vec3 pdot_ref = -(in.body.R.transpose() * in.body.v + in.body.omega_body.cross(p));
      in.qd.segment<3>(3 * i) = kin::footJacobian(i, q).lu().solve(pdot_ref);
    }
    VmcOutput out;
    ASSERT_NE(vmc.compute(in, out), VmcStatus::kBadInput);
    EXPECT_LT((out.tau - out.tau_ff).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Vmc, CartesianSpringHoldsTouchdownPoint) {
  // kcp = 100: the first stance tick latches the foot's world point; after
  // the body moves +1 cm in x (same joint angles, so the foot moved with it)
  // the spring pulls the foot back: F = 100 * (-0.01, 0, 0).
  VirtualModelController vmc(withCartesian(100.0, 0.0), config::kSrb);
  VmcInput in = standing();
  VmcOutput out;
  ASSERT_EQ(vmc.compute(in, out), VmcStatus::kOk);
  EXPECT_LT((out.tau - out.tau_ff).norm(), 1e-12);
  in.body.p.x() += 0.01;
  ASSERT_EQ(vmc.compute(in, out), VmcStatus::kOk);
  for (int i = 0; i < 4; ++i) {
    const Mat3 J = kin::footJacobian(i, vmc_test::legQ(in.q, i));
    const Vec3 expect = J.transpose() * Vec3(-1.0, 0, 0);
    EXPECT_LT((out.tau.segment<3>(3 * i) - out.tau_ff.segment<3>(3 * i) - expect).norm(), 1e-12);
  }
  // reset() forgets the point: the next tick latches the current one.
  vmc.reset();
  ASSERT_EQ(vmc.compute(in, out), VmcStatus::kOk);
  EXPECT_LT((out.tau - out.tau_ff).norm(), 1e-12);
}

TEST(Vmc, QpAnswerSatisfiesKktOfBuiltProblemAndCone) {
  VirtualModelController vmc;
  Rng rng(6);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const VmcInput in = vmc_test::randomInput(rng, 0.8);
    VmcOutput out;
    const VmcStatus st = vmc.compute(in, out);
    ASSERT_EQ(st, VmcStatus::kOk);
    EXPECT_TRUE(out.tau.allFinite());
    EXPECT_LE(vmc_test::rowViolation(out.f_world, in.contact), 1e-9);
    bool any = false;
    for (int i = 0; i < 4; ++i) {
      any = any || in.contact[i];
      if (!in.contact[i]) { EXPECT_EQ(out.f_world.segment<3>(3 * i), Vec3::Zero()); }
    }
    if (!any) continue;
    const auto& p = vmc.lastProblem();
    const auto& s = vmc.lastSolution();
    const Vec12 r = p.H * s.x + p.g + p.A.transpose() * s.y;
    const double scale = 1 + p.g.cwiseAbs().maxCoeff() + (p.H * s.x).cwiseAbs().maxCoeff();
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-8 * scale);
    const Eigen::Matrix<double, 20, 1> Ax = p.A * s.x;
    for (int row = 0; row < 20; ++row) {
      if (s.y[row] > 1e-8 * scale) { EXPECT_NEAR(Ax[row], p.ub[row], 1e-8); }
      if (s.y[row] < -1e-8 * scale) { EXPECT_NEAR(Ax[row], p.lb[row], 1e-8); }
    }
    // The problem solved is the one for this tick's wrench.
    Vec3 rw[4];
    vmc_test::feetFromComWorld(in.body.R, in.q, rw);
    // The forces act at the foot spheres' lowest points, r below the centres.
    for (Vec3& x : rw) x.z() -= config::kRobot.leg.foot_radius;
    const Vec12 g_expect = -2.0 * vmc_test::denseM(rw).transpose() *
                           (vmc_test::wrenchWeight(config::kVmc) * out.wrench_desired);
    for (int c = 0; c < 12; ++c)
      if (in.contact[c / 3]) { EXPECT_NEAR(p.g[c], g_expect[c], 1e-9 * (1 + g_expect.cwiseAbs().maxCoeff())); }
    EXPECT_LT((out.wrench_achieved - vmc_test::denseM(rw) * out.f_world).norm(), 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 2500);
}

TEST(Vmc, FlightPhaseHasNoForces) {
  VirtualModelController vmc;
  VmcInput in = standing();
  for (bool& c : in.contact) c = false;
  in.qd.setConstant(1.0);
  VmcOutput out;
  EXPECT_EQ(vmc.compute(in, out), VmcStatus::kOk);
  EXPECT_EQ(out.qp_status, qp::QpStatus::kOptimal);
  EXPECT_EQ(out.f_world, Vec12::Zero());
  EXPECT_EQ(out.tau_ff, Vec12::Zero());
  // Only the body-relative foot damper acts: tau_i = J^T (-kcd J qd_i).
  for (int i = 0; i < 4; ++i) {
    const Mat3 J = kin::footJacobian(i, vmc_test::legQ(in.q, i));
    const Vec3 expect = J.transpose() * (-15.0 * (J * Vec3::Ones()));
    EXPECT_LT((out.tau.segment<3>(3 * i) - expect).norm(), 1e-12);
  }
}

TEST(Vmc, NonFiniteOrNonRotationInputGivesBadInputAndZeroTorque) {
  VirtualModelController vmc;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int which = 0; which < 12; ++which) {
    VmcInput in = standing();
    switch (which) {
      case 0: in.body.R(1, 2) = nan; break;
      case 1: in.body.p.x() = inf; break;
      case 2: in.body.v.z() = nan; break;
      case 3: in.body.omega_body.y() = -inf; break;
      case 4: in.ref.p.y() = nan; break;
      case 5: in.ref.v.x() = inf; break;
      case 6: in.ref.R(0, 0) = nan; break;
      case 7: in.ref.omega_body.z() = nan; break;
      case 8: in.q[7] = nan; break;
      case 9: in.qd[11] = inf; break;
      case 10: in.body.R *= 1.01; break;                     // not orthonormal
      case 11: in.ref.R = -Mat3::Identity(); break;          // a reflection
    }
    VmcOutput out;
    out.tau.setConstant(3.0);
    EXPECT_EQ(vmc.compute(in, out), VmcStatus::kBadInput) << which;
    EXPECT_EQ(out.status, VmcStatus::kBadInput);
    EXPECT_EQ(out.qp_status, qp::QpStatus::kBadInput);
    EXPECT_EQ(out.tau, Vec12::Zero()) << which;
    EXPECT_EQ(out.f_world, Vec12::Zero());
    EXPECT_TRUE(out.wrench_desired.allFinite() && out.wrench_achieved.allFinite());
  }
  // And the next good tick is normal again.
  VmcOutput out;
  EXPECT_EQ(vmc.compute(standing(), out), VmcStatus::kOk);
}

TEST(Vmc, IterationLimitFallsBackToSplitForcesInCone) {
  // One iteration is not enough once a cone row must enter the active set;
  // the controller must then report kQpFallback with the split-and-clip force.
  config::VmcExtraParams extra = config::kVmcExtra;
  extra.qp_max_iterations = 1;
  VirtualModelController vmc(config::kVmc, config::kSrb, extra);
  VmcInput in = standing();
  in.ref.p = in.body.p + Vec3(0.05, -0.04, 0.0);  // a_ref = 1070 * 5 cm: far outside the cone
  VmcOutput out;
  ASSERT_EQ(vmc.compute(in, out), VmcStatus::kQpFallback);
  EXPECT_NE(out.qp_status, qp::QpStatus::kOptimal);
  EXPECT_LE(vmc_test::rowViolation(out.f_world, in.contact), 0.0);
  const Vec3 share = out.wrench_desired.head<3>() / 4.0;  // (12.9, -10.7, 21.9) N per foot
  for (int i = 0; i < 4; ++i) {
    const double fz = std::clamp(share.z(), 5.0, 250.0);
    EXPECT_NEAR(out.f_world[3 * i + 2], fz, 1e-12);
    EXPECT_NEAR(out.f_world[3 * i + 0], std::clamp(share.x(), -0.5 * fz, 0.5 * fz), 1e-12);
    EXPECT_NEAR(out.f_world[3 * i + 1], std::clamp(share.y(), -0.5 * fz, 0.5 * fz), 1e-12);
  }
  EXPECT_TRUE(out.tau.allFinite());
  // The default controller solves the same tick.
  VirtualModelController normal;
  EXPECT_EQ(normal.compute(in, out), VmcStatus::kOk);
  EXPECT_EQ(out.qp_status, qp::QpStatus::kOptimal);
}

TEST(Vmc, ClosedSrbLoopConvergesToReference) {
  // Apply the achieved wrench to a single rigid body (mass, I_B) with the
  // feet carried along at fixed joint angles: starting ~8 mm and 2 deg off,
  // the body must settle on the reference. This checks the signs of the
  // whole chain (PD -> wrench -> QP -> M f) end to end. (Much larger
  // horizontal errors ask for more than mu m g sideways; the Table I Q,
  // which weights horizontal force 20-25x less than moments in absolute
  // terms but sees 100 N force errors, then gives up the moment: see the
  // README's limitations.)
  VirtualModelController vmc;
  VmcInput in = standing();
  const Vec3 p_ref(0.01, -0.01, 0.29);
  in.ref.p = p_ref;
  in.ref.R = vmc_test::expSo3(Vec3(0, 0, 0.3));
  in.body.p = p_ref + Vec3(-0.006, 0.0045, -0.003);
  in.body.R = in.ref.R * vmc_test::expSo3(Vec3(0.018, -0.024, 0.015));
  const double m = config::kSrb.mass;
  const Vec3 Ib = toVec3(config::kSrb.inertia_diag);
  const double dt = 1e-3;
  const double e0 = (in.body.p - p_ref).norm(), a0 = so3Log(in.ref.R.transpose() * in.body.R).norm();
  for (int n = 0; n < 1500; ++n) {
    VmcOutput out;
    ASSERT_EQ(vmc.compute(in, out), VmcStatus::kOk) << n;
    const Vec3 F = out.wrench_achieved.head<3>();
    const Vec3 Mb = in.body.R.transpose() * out.wrench_achieved.tail<3>();
    const Vec3 acc = F / m + Vec3(0, 0, -9.81);
    const Vec3& w = in.body.omega_body;
    const Vec3 wdot = (Mb - w.cross(Ib.cwiseProduct(w))).cwiseQuotient(Ib);
    in.body.v += dt * acc;
    in.body.p += dt * in.body.v;
    in.body.omega_body += dt * wdot;
    in.body.R = in.body.R * vmc_test::expSo3(dt * in.body.omega_body);
  }
  EXPECT_LT((in.body.p - p_ref).norm(), 0.02 * e0);
  EXPECT_LT(so3Log(in.ref.R.transpose() * in.body.R).norm(), 0.02 * a0);
  EXPECT_LT(in.body.v.norm(), 0.01);
}

TEST(Vmc, TickDoesNotAllocate) {
  // EIGEN_RUNTIME_NO_MALLOC is defined for the whole build: with malloc
  // disallowed, any Eigen heap allocation inside compute() asserts.
  VirtualModelController vmc;
  Rng rng(9);
  std::vector<VmcInput> ins;
  for (int k = 0; k < 200; ++k) ins.push_back(vmc_test::randomInput(rng, 0.7));
  VmcOutput out;
  Eigen::internal::set_is_malloc_allowed(false);
  for (const VmcInput& in : ins) vmc.compute(in, out);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(out.tau.allFinite());
}

TEST(Vmc, AttitudeGainsAreTheExtraParametersNotTableI) {
  // The attitude PD runs on kVmcExtra.attitude_kp_w / attitude_kd_w (Table I's
  // kVmc.kp_w / kd_w stay the paper's): a body rolled by a small angle th and
  // turning at w about x, reference level and still, gets the angular
  // acceleration demand -kp th - kd w of the extra's gains.
  config::VmcExtraParams extra = config::kVmcExtra;
  const double kp[3] = {1000.0, 2000.0, 3000.0}, kd[3] = {30.0, 40.0, 50.0};
  for (int k = 0; k < 3; ++k) {
    extra.attitude_kp_w[k] = kp[k];
    extra.attitude_kd_w[k] = kd[k];
  }
  VirtualModelController vmc(config::kVmc, config::kSrb, extra);
  for (int axis = 0; axis < 3; ++axis) {
    VmcInput in = standing();
    const double th = 1e-4, w = 0.01;
    Vec3 th_v = Vec3::Zero(), w_v = Vec3::Zero();
    th_v[axis] = th;
    w_v[axis] = w;
    in.body.R = vmc_test::expSo3(th_v);
    in.body.omega_body = w_v;
    VmcOutput out;
    vmc.compute(in, out);
    EXPECT_NEAR(out.wdot_ref[axis], -kp[axis] * th - kd[axis] * w, 1e-6) << "axis " << axis;
  }
  // And the default controller uses the configured extra gains, not Table I's.
  VirtualModelController dflt;
  VmcInput in = standing();
  in.body.omega_body = Vec3(0.01, 0.0, 0.0);
  VmcOutput out;
  dflt.compute(in, out);
  EXPECT_NEAR(out.wdot_ref.x(), -config::kVmcExtra.attitude_kd_w[0] * 0.01, 1e-9);
  EXPECT_NE(config::kVmcExtra.attitude_kd_w[0], config::kVmc.kd_w[0]);
}
