// Whole-body dynamics: CRBA mass matrix properties, CRBA vs RNEA vs the
// kinetic energy (three code paths), ABA forward dynamics vs
// H^-1 (tau - c + J^T f), RNEA(ABA(tau)) = tau, and a static standing case
// worked out link by link.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 + Eigen AVX-512 false positive
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "control/dynamics/robot_model.hpp"
#include "dyn_test_util.hpp"
#include "hil/model/articulated_body.hpp"

using namespace omnileap;
using dyntest::randomState;
using dyntest::velocityOf;

namespace {
std::uniform_real_distribution<double> U(-1.0, 1.0);

// sum_i J_i^T f_i.
dyn::VecV footForceGeneralized(const dyn::RobotModel& m, const dyn::RobotState& s, const Vec3 f[4]) {
  dyn::VecV g = dyn::VecV::Zero();
  for (int leg = 0; leg < 4; ++leg) {
    dyn::Mat3V J;
    m.footJacobian(s, leg, J);
    g += J.transpose() * f[leg];
  }
  return g;
}
}  // namespace

TEST(Dynamics, TotalMassIsTheConfiguredWholeRobotMass) {
  const dyn::RobotModel m;
  EXPECT_NEAR(m.totalMass(), config::kSrb.mass, 1e-12);
  EXPECT_NEAR(m.totalMass(), 8.912, 1e-9);
  // The linear block of H is that mass times the identity at any state.
  std::mt19937 rng(10);
  const dyn::RobotState s = randomState(rng);
  dyn::MatV H;
  m.massMatrix(s, H);
  EXPECT_LT((H.block<3, 3>(3, 3) - 8.912 * Mat3::Identity()).norm(), 1e-12);
}

TEST(Dynamics, ZeroPoseIsMirrorSymmetric) {
  // Worked by hand: at q = 0 the robot is left/right symmetric (right legs
  // mirror the left ones) and front/rear symmetric in mass placement, so the
  // CoM is on the z axis at z = 4 (m_hip (-0.02) + m_knee (-0.209 - 0.061)) / M
  // and the mirrored products of inertia (xy, yz) of the whole robot cancel.
  const dyn::RobotModel m;
  const dyn::RobotState s;
  const Vec3 com = m.comWorld(s);
  EXPECT_NEAR(com.x(), 0.0, 1e-15);
  EXPECT_NEAR(com.y(), 0.0, 1e-15);
  EXPECT_NEAR(com.z(), 4.0 * (0.634 * -0.02 + 0.064 * -0.27) / 8.912, 1e-12);
  dyn::MatV H;
  m.massMatrix(s, H);
  EXPECT_NEAR(H(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(H(1, 2), 0.0, 1e-15);
  // Mirrored legs: the FR and FL abad diagonal entries agree.
  EXPECT_NEAR(H(6 + 0, 6 + 0), H(6 + 3, 6 + 3), 1e-15);
  EXPECT_NEAR(H(6 + 1, 6 + 1), H(6 + 4, 6 + 4), 1e-15);
}

TEST(Dynamics, ArmatureIsSpinInertiaTimesGearRatioSquared) {
  // The knee's diagonal entry at q = 0 by hand: knee link inertia about the
  // knee axis (I_yy + m z_c^2) plus 63e-6 * 9.33^2 of rotor armature.
  const dyn::RobotModel m;
  const dyn::RobotState s;
  dyn::MatV H;
  m.massMatrix(s, H);
  const double expect = 248e-6 + 0.064 * 0.061 * 0.061 + 63e-6 * 9.33 * 9.33;
  EXPECT_NEAR(H(6 + 2, 6 + 2), expect, 1e-12);
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  const dyn::RobotModel m;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const dyn::RobotState s = randomState(rng);
    dyn::MatV H;
    m.massMatrix(s, H);
    EXPECT_LT((H - H.transpose()).norm(), 1e-14);
    Eigen::SelfAdjointEigenSolver<dyn::MatV> es(H);
    EXPECT_GT(es.eigenvalues().minCoeff(), 1e-4);
  }
}

TEST(Dynamics, KineticEnergyIsHalfVtHv) {
  // kineticEnergy sums 1/2 v_k^T I_k v_k over bodies (+ armature) without H.
  const dyn::RobotModel m;
  std::mt19937 rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const dyn::RobotState s = randomState(rng);
    dyn::MatV H;
    m.massMatrix(s, H);
    const dyn::VecV v = velocityOf(s);
    EXPECT_NEAR(m.kineticEnergy(s), 0.5 * v.dot(H * v), 1e-12 * (1.0 + m.kineticEnergy(s)));
  }
}

TEST(Dynamics, RneaIsLinearInVdotWithSlopeH) {
  // RNEA(vdot) - RNEA(0) = H vdot: CRBA and RNEA are different recursions.
  const dyn::RobotModel m;
  std::mt19937 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    const dyn::RobotState s = randomState(rng);
    dyn::VecV vdot, tau, c;
    for (int i = 0; i < dyn::kNv; ++i) vdot[i] = 10.0 * U(rng);
    m.inverseDynamics(s, vdot, tau);
    m.biasForces(s, c);
    dyn::MatV H;
    m.massMatrix(s, H);
    EXPECT_LT((tau - c - H * vdot).norm(), 1e-11 * (1.0 + tau.norm()));
  }
}

TEST(Dynamics, StaticGravityBiasIsTheWeightAtTheCom) {
  // At rest, c holds the robot up: base force R^T (0, 0, M g) and moment
  // com_body x that force; joint rows are the gravity torques.
  const dyn::RobotModel m;
  std::mt19937 rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    dyn::RobotState s = randomState(rng);
    s.omega_body.setZero();
    s.v_body.setZero();
    s.qd.setZero();
    dyn::VecV c;
    m.biasForces(s, c);
    const Vec3 F = s.orientation.conjugate() * Vec3(0, 0, m.totalMass() * 9.81);
    const Vec3 com_b = s.orientation.conjugate() * (m.comWorld(s) - s.position);
    EXPECT_LT((c.segment<3>(3) - F).norm(), 1e-12);
    EXPECT_LT((c.head<3>() - com_b.cross(F)).norm(), 1e-12);
  }
}

TEST(Dynamics, CoriolisTermsMatchTheEnergyRate) {
  // With gravity off and tau = 0, dT/dt = v^T (H vdot) + 1/2 v^T Hdot v = 0
  // along the free motion: equivalently v^T c = 1/2 v^T Hdot v. Hdot v is
  // checked by central differences of H along the constant-twist motion.
  dyn::RobotModel m;
  m.setGravity(0.0);
  std::mt19937 rng(15);
  const double h = 1e-6;
  for (int trial = 0; trial < 30; ++trial) {
    const dyn::RobotState s = randomState(rng);
    const dyn::VecV v = velocityOf(s);
    dyn::MatV Hp, Hm;
    m.massMatrix(dyntest::constantTwistState(s, h), Hp);
    m.massMatrix(dyntest::constantTwistState(s, -h), Hm);
    const double vHdotv = v.dot((Hp - Hm) / (2 * h) * v);
    dyn::VecV c;
    m.biasForces(s, c);
    EXPECT_NEAR(v.dot(c), 0.5 * vHdotv, 1e-6 * (1.0 + std::abs(vHdotv)));
  }
}

TEST(Dynamics, AbaAgreesWithCrbaAndRnea) {
  const dyn::RobotModel m;
  std::mt19937 rng(16);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const dyn::RobotState s = randomState(rng);
    Vec12 tau;
    for (int j = 0; j < 12; ++j) tau[j] = 10.0 * U(rng);
    Vec3 f[4];
    for (int leg = 0; leg < 4; ++leg) f[leg] = Vec3(20 * U(rng), 20 * U(rng), 40 + 40 * U(rng));
    dyn::VecV vdot_aba;
    hil::forwardDynamics(m, s, tau, f, vdot_aba);

    dyn::MatV H;
    dyn::VecV c;
    m.massMatrix(s, H);
    m.biasForces(s, c);
    dyn::VecV rhs = footForceGeneralized(m, s, f) - c;
    rhs.tail<12>() += tau;
    const dyn::VecV vdot_ref = H.ldlt().solve(rhs);
    const double err = (vdot_aba - vdot_ref).lpNorm<Eigen::Infinity>() / (1.0 + vdot_ref.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-9);
  }
  std::printf("  ABA vs CRBA+RNEA worst relative error: %.3g\n", worst);
}

TEST(Dynamics, AbaWithoutFootForcesAcceptsNull) {
  const dyn::RobotModel m;
  std::mt19937 rng(17);
  const dyn::RobotState s = randomState(rng);
  const Vec12 tau = Vec12::Constant(1.0);
  const Vec3 zero[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  dyn::VecV a, b;
  hil::forwardDynamics(m, s, tau, nullptr, a);
  hil::forwardDynamics(m, s, tau, zero, b);
  EXPECT_EQ((a - b).norm(), 0.0);
}

TEST(Dynamics, RneaOfAbaReturnsTheAppliedTorques) {
  const dyn::RobotModel m;
  std::mt19937 rng(18);
  for (int trial = 0; trial < 200; ++trial) {
    const dyn::RobotState s = randomState(rng);
    Vec12 tau;
    for (int j = 0; j < 12; ++j) tau[j] = 10.0 * U(rng);
    Vec3 f[4];
    for (int leg = 0; leg < 4; ++leg) f[leg] = Vec3(20 * U(rng), 20 * U(rng), 40 + 40 * U(rng));
    dyn::VecV vdot, gen;
    hil::forwardDynamics(m, s, tau, f, vdot);
    m.inverseDynamics(s, vdot, gen);
    const dyn::VecV expect = [&] {
      dyn::VecV e = footForceGeneralized(m, s, f);
      e.tail<12>() += tau;
      return e;
    }();
    EXPECT_LT((gen - expect).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + expect.lpNorm<Eigen::Infinity>()));
  }
}

TEST(Dynamics, FreeFallAcceleratesTheWholeRobotAtG) {
  // No torques on a robot at rest: the CoM falls at exactly g (no other
  // external force), whatever the attitude and posture.
  const dyn::RobotModel m;
  std::mt19937 rng(19);
  for (int trial = 0; trial < 20; ++trial) {
    dyn::RobotState s = randomState(rng);
    s.omega_body.setZero();
    s.v_body.setZero();
    s.qd.setZero();
    dyn::VecV vdot;
    hil::forwardDynamics(m, s, Vec12::Zero(), nullptr, vdot);
    // CoM acceleration = (1/M) d/dt (linear momentum) = sum over bodies of
    // m_k a_com_k; at rest it is linear in vdot: use the momentum's rate by
    // differencing the momentum after a tiny velocity step.
    const double dt = 1e-7;
    dyn::RobotState s2 = s;
    s2.omega_body += dt * vdot.head<3>();
    s2.v_body += dt * vdot.segment<3>(3);
    s2.qd += dt * vdot.tail<12>();
    const Vec3 a_com = (m.spatialMomentumWorld(s2).tail<3>() - m.spatialMomentumWorld(s).tail<3>()) / (dt * m.totalMass());
    EXPECT_LT((a_com - Vec3(0, 0, -9.81)).norm(), 1e-6);
  }
}

TEST(Dynamics, StandingPostureTorquesBalanceGravity) {
  // Level trunk in the standing posture at rest, vertical foot forces
  // carrying the weight with zero net moment about the CoM. Then
  // tau = c_joints - sum J^T f, and each joint torque must equal, by the
  // static balance of the links below it (worked out here from positions
  // and masses only), -axis . sum(r x F) over the subtree's external forces.
  const dyn::RobotModel m;
  dyn::RobotState s;
  s.position = Vec3(0, 0, 0.28);
  for (int leg = 0; leg < 4; ++leg)
    for (int j = 0; j < 3; ++j) s.q[3 * leg + j] = config::kStandJoint[j];
  const double W = m.totalMass() * 9.81;
  const Vec3 com = m.comWorld(s);
  // Vertical forces fz_i: sum = W, sum fz_i (x_i - x_c) = 0, sum fz_i (y_i - y_c) = 0;
  // least-norm solution of the 3x4 system.
  Eigen::Matrix<double, 3, 4> A;
  Vec3 p[4];
  for (int leg = 0; leg < 4; ++leg) {
    p[leg] = m.footPositionWorld(s, leg);
    A.col(leg) << 1.0, p[leg].x() - com.x(), p[leg].y() - com.y();
  }
  const Vec4 fz = A.transpose() * (A * A.transpose()).ldlt().solve(Vec3(W, 0, 0));
  Vec3 f[4];
  for (int leg = 0; leg < 4; ++leg) {
    f[leg] = Vec3(0, 0, fz[leg]);
    EXPECT_GT(fz[leg], 0.0);
  }
  EXPECT_NEAR(fz.sum(), W, 1e-9);
  dyn::VecV c;
  m.biasForces(s, c);
  const dyn::VecV Jf = footForceGeneralized(m, s, f);
  // Base rows: the foot forces carry the trunk exactly.
  EXPECT_LT((c.head<6>() - Jf.head<6>()).norm(), 1e-9);
  const Vec12 tau = c.tail<12>() - Jf.tail<12>();

  dyn::TreeKinematics kin;
  m.kinematics(s, kin);
  const Vec3 g(0, 0, -9.81);
  for (int leg = 0; leg < 4; ++leg) {
    for (int j = 0; j < 3; ++j) {
      const int k = 3 * leg + j;
      const Vec3 axis = kin.R_world[k].col(m.link(k).axis_index) * m.link(k).axis_sign;
      Vec3 moment = (p[leg] - kin.p_world[k]).cross(f[leg]);
      for (int b = k; b <= 3 * leg + 2; ++b) {
        const Vec3 com_b = kin.p_world[b] + kin.R_world[b] * m.link(b).inertia.com();
        moment += (com_b - kin.p_world[k]).cross(m.link(b).inertia.m * g);
      }
      EXPECT_NEAR(tau[k], -axis.dot(moment), 1e-10) << "joint " << k;
    }
    // Sanity of magnitude: about a quarter of the weight on each foot, the
    // knee holds it with a lever arm under the link length.
    EXPECT_LT(std::abs(tau[3 * leg + 2]), 0.25 * W * 0.2);
  }
}

TEST(Dynamics, NoEigenHeapInAnyEntryPoint) {
  // With EIGEN_RUNTIME_NO_MALLOC, Eigen asserts on any allocation while
  // malloc is disallowed (check build: asserts are live).
  const dyn::RobotModel m;
  std::mt19937 rng(40);
  dyn::RobotState s = randomState(rng);
  dyn::MatV H;
  dyn::VecV c, vdot;
  dyn::Mat3V J;
  const Vec3 f[4] = {Vec3(0, 0, 10), Vec3(0, 0, 10), Vec3(0, 0, 10), Vec3(0, 0, 10)};
  Eigen::internal::set_is_malloc_allowed(false);
  m.massMatrix(s, H);
  m.biasForces(s, c);
  m.inverseDynamics(s, c, vdot);
  m.footJacobian(s, 0, J);
  const Vec3 b = m.footBiasAcceleration(s, 1) + m.footVelocityWorld(s, 2) + m.comWorld(s);
  const double e = m.kineticEnergy(s) + m.potentialEnergy(s) + m.spatialMomentumWorld(s).norm();
  hil::forwardDynamics(m, s, Vec12::Ones(), f, vdot);
  hil::integrate(s, vdot, 1e-3);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(b.allFinite() && std::isfinite(e) && vdot.allFinite() && H.allFinite());
}
