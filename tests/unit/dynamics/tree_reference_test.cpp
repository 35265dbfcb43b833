// The specialised CRBA and RNEA of control/dynamics (coordinate-axis joint
// rotations as one cos/sin pair, closed-form composite-inertia shift)
// against the textbook algorithms written here with full 6x6 transforms and
// inertias (Featherstone RBDA Tables 5.1 and 6.2, floating base): equal to
// rounding (1e-12 relative) on random states.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 + Eigen AVX-512 false positive
#include <gtest/gtest.h>

#include <cstdio>

#include "control/dynamics/robot_model.hpp"
#include "dyn_test_util.hpp"

using namespace omnileap;

namespace {

constexpr int n = dyn::kNumLinks;

using dyntest::crf;
using dyntest::crm;

dyn::MatV textbookCrba(const dyn::RobotModel& m, const dyn::RobotState& s) {
  Mat6 X[n], Ic[n];
  for (int k = 0; k < n; ++k) {
    X[k] = m.jointTransform(k, s.q[k]).matrix();
    Ic[k] = m.link(k).inertia.matrix();
  }
  Mat6 Ic0 = m.baseInertia().matrix();
  for (int k = n - 1; k >= 0; --k) {
    const int p = m.link(k).parent;
    (p < 0 ? Ic0 : Ic[p]) += X[k].transpose() * Ic[k] * X[k];
  }
  dyn::MatV H = dyn::MatV::Zero();
  H.topLeftCorner<6, 6>() = Ic0;
  for (int k = 0; k < n; ++k) {
    Vec6 F = Ic[k] * m.motionSubspace(k);
    H(6 + k, 6 + k) = m.motionSubspace(k).dot(F) + m.link(k).armature;
    int j = k;
    while (m.link(j).parent >= 0) {
      F = X[j].transpose() * F;
      j = m.link(j).parent;
      H(6 + j, 6 + k) = H(6 + k, 6 + j) = m.motionSubspace(j).dot(F);
    }
    F = X[j].transpose() * F;
    H.block<6, 1>(0, 6 + k) = F;
    H.block<1, 6>(6 + k, 0) = F.transpose();
  }
  return H;
}

dyn::VecV textbookRnea(const dyn::RobotModel& m, const dyn::RobotState& s, const dyn::VecV& vdot) {
  Mat6 X[n];
  Vec6 v[n], a[n], f[n];
  Vec6 v0, a0;
  v0 << s.omega_body, s.v_body;
  a0 = vdot.head<6>() + m.gravityBaseAcceleration(s);
  for (int k = 0; k < n; ++k) {
    const int p = m.link(k).parent;
    X[k] = m.jointTransform(k, s.q[k]).matrix();
    const Vec6 S = m.motionSubspace(k);
    v[k] = X[k] * (p < 0 ? v0 : v[p]) + S * s.qd[k];
    a[k] = X[k] * (p < 0 ? a0 : a[p]) + S * vdot[6 + k] + crm(v[k]) * S * s.qd[k];
    const Mat6 I = m.link(k).inertia.matrix();
    f[k] = I * a[k] + crf(v[k]) * I * v[k];
  }
  const Mat6 I0 = m.baseInertia().matrix();
  Vec6 f0 = I0 * a0 + crf(v0) * I0 * v0;
  dyn::VecV tau;
  for (int k = n - 1; k >= 0; --k) {
    tau[6 + k] = m.motionSubspace(k).dot(f[k]) + m.link(k).armature * vdot[6 + k];
    const int p = m.link(k).parent;
    (p < 0 ? f0 : f[p]) += X[k].transpose() * f[k];
  }
  tau.head<6>() = f0;
  return tau;
}

double relDiff(const dyn::MatV& a, const dyn::MatV& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / (1.0 + b.lpNorm<Eigen::Infinity>());
}
double relDiff(const dyn::VecV& a, const dyn::VecV& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / (1.0 + b.lpNorm<Eigen::Infinity>());
}

}  // namespace

TEST(TreeReference, MassMatrixEqualsTextbookCrba) {
  const dyn::RobotModel m;
  ASSERT_TRUE(m.legsUniform());  // so the four-legs-at-once CRBA/RNEA are the ones tested here
  std::mt19937 rng(51);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const dyn::RobotState s = dyntest::randomState(rng);
    dyn::MatV H;
    m.massMatrix(s, H);
    const double e = relDiff(H, textbookCrba(m, s));
    worst = std::max(worst, e);
    EXPECT_LT(e, 1e-12) << "trial " << trial;
    EXPECT_EQ((H - H.transpose()).norm(), 0.0);  // written symmetric, not just close
  }
  std::printf("  specialised vs textbook CRBA worst relative difference: %.3g\n", worst);
}

TEST(TreeReference, InverseDynamicsAndBiasEqualTextbookRnea) {
  const dyn::RobotModel m;
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const dyn::RobotState s = dyntest::randomState(rng, trial % 3 == 0 ? 3.0 : 1.0);
    dyn::VecV vdot;
    for (int i = 0; i < dyn::kNv; ++i) vdot[i] = 20.0 * U(rng);
    dyn::VecV tau, c;
    m.inverseDynamics(s, vdot, tau);
    m.biasForces(s, c);
    const double e1 = relDiff(tau, textbookRnea(m, s, vdot));
    const double e2 = relDiff(c, textbookRnea(m, s, dyn::VecV::Zero()));
    worst = std::max(worst, std::max(e1, e2));
    EXPECT_LT(e1, 1e-12) << "trial " << trial;
    EXPECT_LT(e2, 1e-12) << "trial " << trial;
  }
  std::printf("  specialised vs textbook RNEA worst relative difference: %.3g\n", worst);
}

TEST(TreeReference, MassMatrixAndBiasIsBothCallsExactly) {
  const dyn::RobotModel m;
  std::mt19937 rng(53);
  for (int trial = 0; trial < 50; ++trial) {
    const dyn::RobotState s = dyntest::randomState(rng, 2.0);
    dyn::MatV H1, H2;
    dyn::VecV c1, c2;
    m.massMatrix(s, H1);
    m.biasForces(s, c1);
    m.massMatrixAndBias(s, H2, c2);
    EXPECT_EQ((H1 - H2).norm(), 0.0);
    EXPECT_EQ((c1 - c2).norm(), 0.0);
  }
}
