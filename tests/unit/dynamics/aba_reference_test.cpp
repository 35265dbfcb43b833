// The specialised ABA of hil/model (coordinate-axis Givens rotations,
// articulated inertias as 21 numbers, closed-form shift to the parent)
// against the textbook algorithm written here with full 6x6 matrices
// (Featherstone, RBDA Table 7.1 + the floating-base root of section 9.4):
// the fast path must reproduce the general one to rounding (1e-12
// relative) on random states, torques and foot forces.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 + Eigen AVX-512 false positive
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Cholesky>

#include "control/dynamics/robot_model.hpp"
#include "dyn_test_util.hpp"
#include "hil/model/articulated_body.hpp"
#include "hil/model/articulated_body_legs.hpp"

using namespace omnileap;

namespace {

using dyntest::crf;
using dyntest::crm;

dyn::VecV textbookAba(const dyn::RobotModel& m, const dyn::RobotState& s, const Vec12& tau, const Vec3 f_world[4]) {
  constexpr int n = dyn::kNumLinks;
  dyn::TreeKinematics kin;
  m.kinematics(s, kin);
  Mat6 X[n], IA[n];
  Vec6 v[n], c[n], pA[n], S[n], U[n], a[n];
  double D[n], u[n];
  Vec6 v0;
  v0 << s.omega_body, s.v_body;
  for (int k = 0; k < n; ++k) {
    const dyn::LinkModel& l = m.link(k);
    X[k] = m.jointTransform(k, s.q[k]).matrix();
    S[k] = m.motionSubspace(k);
    const Vec6 vj = S[k] * s.qd[k];
    v[k] = X[k] * (l.parent < 0 ? v0 : v[l.parent]) + vj;
    c[k] = crm(v[k]) * vj;
    IA[k] = l.inertia.matrix();
    pA[k] = crf(v[k]) * IA[k] * v[k];
  }
  for (int leg = 0; leg < 4; ++leg) {
    // Foot force as a spatial force in knee-link coordinates about its origin.
    const int k = dyn::kneeLink(leg);
    const Vec3 f = kin.R_world[k].transpose() * f_world[leg];
    Vec6 fe;
    fe << m.footOffset(leg).cross(f), f;
    pA[k] -= fe;
  }
  Mat6 IA0 = m.baseInertia().matrix();
  Vec6 pA0 = crf(v0) * IA0 * v0;
  for (int k = n - 1; k >= 0; --k) {
    const dyn::LinkModel& l = m.link(k);
    U[k] = IA[k] * S[k];
    D[k] = S[k].dot(U[k]) + l.armature;
    u[k] = tau[k] - S[k].dot(pA[k]);
    const Mat6 Ia = IA[k] - U[k] * U[k].transpose() / D[k];
    const Vec6 pa = pA[k] + Ia * c[k] + U[k] * u[k] / D[k];
    Mat6& IAp = l.parent < 0 ? IA0 : IA[l.parent];
    Vec6& pAp = l.parent < 0 ? pA0 : pA[l.parent];
    IAp += X[k].transpose() * Ia * X[k];
    pAp += X[k].transpose() * pa;
  }
  const Vec6 a0 = IA0.llt().solve(-pA0);
  dyn::VecV vdot;
  for (int k = 0; k < n; ++k) {
    const dyn::LinkModel& l = m.link(k);
    a[k] = X[k] * (l.parent < 0 ? a0 : a[l.parent]) + c[k];
    const double qdd = (u[k] - U[k].dot(a[k])) / D[k];
    a[k] += S[k] * qdd;
    vdot[6 + k] = qdd;
  }
  vdot.head<6>() = a0 - m.gravityBaseAcceleration(s);
  return vdot;
}

}  // namespace

TEST(AbaReference, SpecialisedAbaEqualsTextbookSixBySixAba) {
  const dyn::RobotModel m;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const dyn::RobotState s = dyntest::randomState(rng, trial % 3 == 0 ? 3.0 : 1.0);
    Vec12 tau;
    for (int j = 0; j < 12; ++j) tau[j] = 20.0 * U(rng);
    Vec3 f[4];
    for (int leg = 0; leg < 4; ++leg) f[leg] = Vec3(30 * U(rng), 30 * U(rng), 60 + 60 * U(rng));
    dyn::VecV fast, fast_trig;
    hil::forwardDynamics(m, s, tau, f, fast);
    hil::forwardDynamics(m, s, hil::jointTrig(s.q), tau, f, fast_trig);
    const dyn::VecV ref = textbookAba(m, s, tau, f);
    const double err = (fast - ref).lpNorm<Eigen::Infinity>() / (1.0 + ref.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-12) << "trial " << trial;
    EXPECT_EQ((fast - fast_trig).norm(), 0.0);  // the two overloads are one computation
  }
  std::printf("  specialised vs textbook ABA worst relative difference: %.3g\n", worst);
}

TEST(AbaReference, FlightWithoutFootForcesEqualsTextbook) {
  const dyn::RobotModel m;
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Vec3 zero[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (int trial = 0; trial < 50; ++trial) {
    const dyn::RobotState s = dyntest::randomState(rng, 2.0);
    Vec12 tau;
    for (int j = 0; j < 12; ++j) tau[j] = 10.0 * U(rng);
    dyn::VecV fast;
    hil::forwardDynamics(m, s, tau, nullptr, fast);
    const dyn::VecV ref = textbookAba(m, s, tau, zero);
    EXPECT_LT((fast - ref).lpNorm<Eigen::Infinity>() / (1.0 + ref.lpNorm<Eigen::Infinity>()), 1e-12);
  }
}

// The four-legs-at-once ABA (SIMD lanes) against the link-by-link one and
// the textbook: the same formulas, so equal to rounding, on random states
// with and without foot forces; and its topology check accepts this robot.
TEST(AbaReference, FourLegLanesEqualLinkByLinkAndTextbook) {
  const dyn::RobotModel m;
  const hil::LegBatchAba legs(m);
  ASSERT_TRUE(legs.usable());
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const dyn::RobotState s = dyntest::randomState(rng, trial % 3 == 0 ? 3.0 : 1.0);
    Vec12 tau;
    for (int j = 0; j < 12; ++j) tau[j] = 20.0 * U(rng);
    Vec3 f[4];
    for (int leg = 0; leg < 4; ++leg) f[leg] = Vec3(30 * U(rng), 30 * U(rng), 60 + 60 * U(rng));
    const bool flight = trial % 4 == 1;
    const hil::JointTrig trig = hil::jointTrig(s.q);
    dyn::VecV lanes, per_link, via_model;
    legs.forwardDynamics(m, s, trig, tau, flight ? nullptr : f, lanes);
    hil::forwardDynamicsPerLink(m, s, trig, tau, flight ? nullptr : f, per_link);
    hil::forwardDynamics(m, s, trig, tau, flight ? nullptr : f, via_model);
    const Vec3 zero[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    const dyn::VecV ref = textbookAba(m, s, tau, flight ? zero : f);
    const double scale = 1.0 + ref.lpNorm<Eigen::Infinity>();
    const double err = (lanes - per_link).lpNorm<Eigen::Infinity>() / scale;
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-12) << "trial " << trial;
    EXPECT_LT((lanes - ref).lpNorm<Eigen::Infinity>() / scale, 1e-12) << "trial " << trial;
    EXPECT_EQ((lanes - via_model).norm(), 0.0);  // forwardDynamics takes the lane path here
  }
  std::printf("  four-leg lanes vs link-by-link ABA worst relative difference: %.3g\n", worst);
}

// The lane algorithms' topology check: this robot's legs share one
// topology; a tree whose legs differ (one knee about x instead of y) is
// refused, so the model would run link by link.
TEST(AbaReference, LaneTopologyCheckRefusesLegsThatDiffer) {
  dyn::RobotModel m;
  EXPECT_TRUE(m.legsUniform());
  EXPECT_TRUE(hil::LegBatchAba(m).usable());
  dyn::LegLevelModel levels[3];
  dyn::LegLanes foot[3];
  EXPECT_TRUE(dyn::buildLegLevels(m, levels, foot));
  // RobotModel has no public setter for a link: a const_cast on a
  // non-const model is the test's way to make one leg different.
  const_cast<dyn::LinkModel&>(m.link(dyn::kneeLink(2))).axis_index = 0;
  EXPECT_FALSE(dyn::buildLegLevels(m, levels, foot));
}
