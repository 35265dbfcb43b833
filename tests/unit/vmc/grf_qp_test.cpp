// The GRF QP: H and g against the dense textbook formula, the cost identity,
// wrench reproduction with a bound derived from optimality, cone feasibility,
// swing feet, KKT of the solver's answer on the built problem, fallback.
// GCC 12 with -march=native (AVX-512) reports a false -Wmaybe-uninitialized
// inside Eigen's GEMV reduction for the dense 12x12 reference products.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <gtest/gtest.h>

#include "control/qp/dense_qp_sizes.hpp"
#include "control/vmc/grf_qp.hpp"
#include "vmc_test_util.hpp"

using namespace omnileap;
using namespace omnileap::vmc;
using vmc_test::Rng;

namespace {

struct Instance {
  Mat3 R;
  Vec12 q;
  Vec3 r[4];
  Mat3 J[4];
  bool contact[4];
};

Instance randomInstance(Rng& rng, double p_contact = 1.0) {
  const vmc::VmcInput in = vmc_test::randomInput(rng, p_contact);
  Instance s;
  s.R = in.body.R;
  s.q = in.q;
  vmc_test::feetWorld(s.R, s.q, s.r);
  for (int i = 0; i < 4; ++i) {
    s.J[i] = kin::footJacobian(i, vmc_test::legQ(s.q, i));
    s.contact[i] = in.contact[i];
  }
  return s;
}

GrfQpProblem build(const Instance& s, const Vec6& N) {
  const GrfQpWeights w = grfQpWeights();
  GrfQpProblem p;
  setGrfConstraintMatrix(w, p);
  setGrfBounds(w, s.contact, p);
  setGrfCost(w, s.R, s.r, s.J, s.contact, N, p);
  return p;
}

// A force strictly inside every cone (mu 0.5, 5..250 N): fz in [20, 150],
// |fx|, |fy| <= 0.8 mu fz.
Vec12 interiorForce(Rng& rng) {
  Vec12 f;
  for (int i = 0; i < 4; ++i) {
    const double fz = rng.uni(20, 150);
    f[3 * i + 0] = rng.uni(-0.4, 0.4) * fz;
    f[3 * i + 1] = rng.uni(-0.4, 0.4) * fz;
    f[3 * i + 2] = fz;
  }
  return f;
}

// KKT of min 1/2 x'Hx + g'x, lb <= Ax <= ub, with the solver's sign rule
// (y > 0 only at the upper bound, y < 0 only at the lower), scale-aware.
void expectKkt(const GrfQpProblem& p, const GrfQpSolution& s) {
  const Vec12 grad = p.H * s.x + p.g;
  const double scale = 1.0 + p.g.cwiseAbs().maxCoeff() + (p.H * s.x).cwiseAbs().maxCoeff();
  EXPECT_LT((grad + p.A.transpose() * s.y).cwiseAbs().maxCoeff(), 1e-8 * scale) << "stationarity";
  const Eigen::Matrix<double, 20, 1> Ax = p.A * s.x;
  for (int k = 0; k < 20; ++k) {
    EXPECT_GE(Ax[k], p.lb[k] - 1e-9) << "row " << k;
    EXPECT_LE(Ax[k], p.ub[k] + 1e-9) << "row " << k;
    const double ytol = 1e-8 * scale;
    if (s.y[k] > ytol) { EXPECT_NEAR(Ax[k], p.ub[k], 1e-8) << "complementarity row " << k; }
    if (s.y[k] < -ytol) { EXPECT_NEAR(Ax[k], p.lb[k], 1e-8) << "complementarity row " << k; }
  }
}

}  // namespace

TEST(GrfQp, CostMatchesDenseFormula) {
  // H = 2 (M'QM + T'Rw T), g = -2 M'QN with T = blockdiag(-J_i^T R^T), all
  // built densely here; and 1/2 f'Hf + g'f + N'QN equals the paper's cost.
  Rng rng(11);
  for (int k = 0; k < 500; ++k) {
    const Instance s = randomInstance(rng);
    Vec6 N;
    N << rng.vec(-150, 150), rng.vec(-20, 20);
    const GrfQpProblem p = build(s, N);
    const auto M = vmc_test::denseM(s.r);
    const Mat6 Q = vmc_test::wrenchWeight(config::kVmc);
    const Mat12 T = vmc_test::torqueMap(s.R, s.q);
    const Mat12 W = vmc_test::torqueWeight(config::kVmc);
    const Mat12 H = 2.0 * (M.transpose() * Q * M + T.transpose() * W * T);
    const Vec12 g = -2.0 * M.transpose() * Q * N;
    EXPECT_LT((p.H - H).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
    EXPECT_LT((p.g - g).cwiseAbs().maxCoeff(), 1e-12 * g.cwiseAbs().maxCoeff());
    EXPECT_EQ((p.H - p.H.transpose()).cwiseAbs().maxCoeff(), 0.0) << "exactly symmetric";
    const Vec12 f = interiorForce(rng);
    const double c = N.dot(Q * N);
    const double J = vmc_test::vmcCost(s.r, s.R, s.q, N, f);
    EXPECT_NEAR(0.5 * f.dot(p.H * f) + p.g.dot(f) + c, J, 1e-9 * (c + J));
  }
}

TEST(GrfQp, ConstraintRowsAsSpecified) {
  const Instance s = [] { Rng r(3); return randomInstance(r); }();
  const GrfQpProblem p = build(s, Vec6::Zero());
  const double mu = config::kVmc.mu;
  for (int i = 0; i < 4; ++i) {
    // Probe each row with unit forces of foot i: row . e_x, e_y, e_z.
    for (int row = 0; row < 20; ++row) {
      const int foot = row / 5;
      for (int c = 0; c < 12; ++c)
        if (c / 3 != foot) { EXPECT_EQ(p.A(row, c), 0.0); }
    }
    const int r0 = 5 * i, c0 = 3 * i;
    EXPECT_EQ(p.A(r0 + 0, c0 + 0), 1.0); EXPECT_EQ(p.A(r0 + 0, c0 + 2), -mu); EXPECT_EQ(p.ub[r0 + 0], 0.0);
    EXPECT_EQ(p.A(r0 + 1, c0 + 0), 1.0); EXPECT_EQ(p.A(r0 + 1, c0 + 2), mu);  EXPECT_EQ(p.lb[r0 + 1], 0.0);
    EXPECT_EQ(p.A(r0 + 2, c0 + 1), 1.0); EXPECT_EQ(p.A(r0 + 2, c0 + 2), -mu); EXPECT_EQ(p.ub[r0 + 2], 0.0);
    EXPECT_EQ(p.A(r0 + 3, c0 + 1), 1.0); EXPECT_EQ(p.A(r0 + 3, c0 + 2), mu);  EXPECT_EQ(p.lb[r0 + 3], 0.0);
    EXPECT_EQ(p.A(r0 + 4, c0 + 2), 1.0);
    EXPECT_EQ(p.lb[r0 + 4], 5.0);
    EXPECT_EQ(p.ub[r0 + 4], 250.0);
    EXPECT_TRUE(std::isinf(p.lb[r0]) && p.lb[r0] < 0);
    EXPECT_TRUE(std::isinf(p.ub[r0 + 1]) && p.ub[r0 + 1] > 0);
  }
}

// Why this tolerance: let f* be any feasible force with M f* = N exactly.
// The QP optimum f costs no more than f*, and its cost is e'Qe + tau'Rw tau
// with e = M f - N, so  e'Qe <= tau*' Rw tau*  (the torque penalty of f*).
// Per component |e_k| <= sqrt(tau*' Rw tau* / Q_k): with Rw ~ 1e-5..5e-4 and
// torques of a few N m this is a fraction of a newton against wrenches of
// hundreds of newtons. The bound is rigorous, not a fitted number.
TEST(GrfQp, AchievableWrenchIsReproducedWithinTorquePenaltyBound) {
  Rng rng(5);
  qp::DenseQpSolver<12, 20> solver;
  double worst_ratio = 0;
  for (int k = 0; k < 3000; ++k) {
    const Instance s = randomInstance(rng);
    const Vec12 fstar = interiorForce(rng);
    const Vec6 N = vmc_test::denseM(s.r) * fstar;
    const GrfQpProblem p = build(s, N);
    GrfQpSolution sol;
    ASSERT_EQ(solver.solve(p, sol), qp::QpStatus::kOptimal);
    const Vec6 e = wrenchOf(s.r, sol.x) - N;
    const Vec12 tau_star = vmc_test::torqueMap(s.R, s.q) * fstar;
    const double budget = tau_star.dot(vmc_test::torqueWeight(config::kVmc) * tau_star);
    const double eQe = e.dot(vmc_test::wrenchWeight(config::kVmc) * e);
    EXPECT_LE(eQe, budget * (1 + 1e-9) + 1e-9);
    for (int c = 0; c < 6; ++c)
      EXPECT_LE(std::abs(e[c]), std::sqrt(budget / config::kVmc.Q_diag[c]) + 1e-9);
    // The budget itself is small: under 1 % of the wrench's force.
    EXPECT_LT(std::sqrt(budget), 0.01 * N.head<3>().norm());
    worst_ratio = std::max(worst_ratio, eQe / budget);
  }
  EXPECT_LE(worst_ratio, 1.0);
}

TEST(GrfQp, GravityOnFourSymmetricFeet) {
  // Standing posture, level body: the four feet are mirror images, so the
  // answer is mirror-symmetric; the vertical forces sum to m g within the
  // bound above (f* = m g / 4 straight up on each foot).
  Instance s;
  s.R = Mat3::Identity();
  for (int i = 0; i < 4; ++i) s.q.segment<3>(3 * i) = Vec3(0, -0.8, 1.6);
  vmc_test::feetWorld(s.R, s.q, s.r);
  for (int i = 0; i < 4; ++i) {
    s.J[i] = kin::footJacobian(i, vmc_test::legQ(s.q, i));
    s.contact[i] = true;
  }
  const double mg = config::kSrb.mass * 9.81;
  Vec6 N;
  N << 0, 0, mg, 0, 0, 0;
  const GrfQpProblem p = build(s, N);
  qp::DenseQpSolver<12, 20> solver;
  GrfQpSolution sol;
  ASSERT_EQ(solver.solve(p, sol), qp::QpStatus::kOptimal);
  const Vec12& f = sol.x;
  Vec12 fstar = Vec12::Zero();
  for (int i = 0; i < 4; ++i) fstar[3 * i + 2] = mg / 4;
  const Vec12 ts = vmc_test::torqueMap(s.R, s.q) * fstar;
  const double budget = ts.dot(vmc_test::torqueWeight(config::kVmc) * ts);
  const Vec6 e = wrenchOf(s.r, f) - N;
  EXPECT_LE(std::abs(e[2]), std::sqrt(budget / 10.0) + 1e-12);
  EXPECT_LE(e.dot(vmc_test::wrenchWeight(config::kVmc) * e), budget + 1e-12);
  // Mirror symmetry: FR<->FL (y flips), RR<->RL. Tolerance: H's condition
  // number is ~2e6 (the internal-force directions are only held by the
  // 1e-5 torque weights), so round-off of 1e-16 relative on ~100 N forces
  // can move the answer by ~2e6 * 1e-16 * 100 * (a few) ~ 1e-7 N.
  for (int a : {0, 2}) {
    const int b = a + 1;
    EXPECT_NEAR(f[3 * a + 0], f[3 * b + 0], 1e-6);
    EXPECT_NEAR(f[3 * a + 1], -f[3 * b + 1], 1e-6);
    EXPECT_NEAR(f[3 * a + 2], f[3 * b + 2], 1e-6);
  }
  for (int i = 0; i < 4; ++i) { EXPECT_GT(f[3 * i + 2], 5.0); }
}

TEST(GrfQp, RandomStatesStayInConeAndSwingFeetCarryNothing) {
  Rng rng(8);
  qp::DenseQpSolver<12, 20> solver;
  const GrfQpWeights w = grfQpWeights();
  int with_swing = 0;
  for (int k = 0; k < 5000; ++k) {
    Instance s = randomInstance(rng, 0.7);
    bool any = false;
    for (bool c : s.contact) any = any || c;
    if (!any) continue;
    Vec6 N;  // far from achievable too: big lateral forces and moments
    N << rng.vec(-300, 300), rng.vec(-60, 60);
    N[2] = rng.uni(-50, 450);
    const GrfQpProblem p = build(s, N);
    GrfQpSolution sol;
    ASSERT_EQ(solver.solve(p, sol), qp::QpStatus::kOptimal);
    expectKkt(p, sol);
    Vec12 f = sol.x;
    clipIntoCone(w, s.contact, f);
    EXPECT_LT((f - sol.x).cwiseAbs().maxCoeff(), 1e-8) << "clipping is round-off only";
    EXPECT_LE(vmc_test::rowViolation(f, s.contact), 1e-9);
    for (int i = 0; i < 4; ++i)
      if (!s.contact[i]) {
        ++with_swing;
        EXPECT_EQ(f.segment<3>(3 * i), Vec3::Zero());
        EXPECT_LT(sol.x.segment<3>(3 * i).cwiseAbs().maxCoeff(), 1e-9);
      }
  }
  EXPECT_GT(with_swing, 1000);
}

TEST(GrfQp, StanceBlocksUnchangedBySwingFeet) {
  // A swing foot only replaces its own rows/columns: the stance-stance part
  // of H and g equals the all-contact problem's.
  Rng rng(21);
  for (int k = 0; k < 200; ++k) {
    Instance s = randomInstance(rng);
    Vec6 N;
    N << rng.vec(-100, 100), rng.vec(-10, 10);
    const GrfQpProblem full = build(s, N);
    for (int i = 0; i < 4; ++i) s.contact[i] = rng.coin(0.5);
    const GrfQpProblem part = build(s, N);
    for (int i = 0; i < 12; ++i) {
      if (!s.contact[i / 3]) {
        EXPECT_EQ(part.g[i], 0.0);
        continue;
      }
      EXPECT_EQ(part.g[i], full.g[i]);
      for (int j = 0; j < 12; ++j)
        EXPECT_EQ(part.H(i, j), s.contact[j / 3] ? full.H(i, j) : 0.0);
    }
  }
}

TEST(GrfQp, FallbackSplitsForceAndClipsIntoCone) {
  const GrfQpWeights w = grfQpWeights();
  const bool c3[4] = {true, false, true, true};
  Vec6 N;
  N << 30, -3, 90, 5, 5, 5;
  Vec12 f;
  fallbackForces(w, c3, N, f);
  // 90 / 3 = 30 N each; fx 10 (inside mu fz = 15), fy -1.
  for (int i : {0, 2, 3}) {
    EXPECT_NEAR(f[3 * i + 0], 10.0, 1e-12);
    EXPECT_NEAR(f[3 * i + 1], -1.0, 1e-12);
    EXPECT_NEAR(f[3 * i + 2], 30.0, 1e-12);
  }
  EXPECT_EQ(f.segment<3>(3), Vec3::Zero());
  // Falling (N_z < 0) and sideways: fz clamps to f_min = 5, fx to mu fz = 2.5.
  N << 200, -200, -40, 0, 0, 0;
  fallbackForces(w, c3, N, f);
  for (int i : {0, 2, 3}) {
    EXPECT_EQ(f[3 * i + 2], 5.0);
    EXPECT_EQ(f[3 * i + 0], 2.5);
    EXPECT_EQ(f[3 * i + 1], -2.5);
  }
  EXPECT_LE(vmc_test::rowViolation(f, c3), 0.0);
}
