// Conservation laws of the free-flying robot (no contact, no torques, no
// damping): spatial momentum without gravity, total energy with gravity.
// Both follow from the equations of motion alone, so they check ABA's
// accelerations and the integrator together against physics, not against
// another code path.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 + Eigen AVX-512 false positive
#include <gtest/gtest.h>

#include <cstdio>

#include "control/dynamics/robot_model.hpp"
#include "dyn_test_util.hpp"
#include "hil/model/articulated_body.hpp"

using namespace omnileap;

namespace {

// Classic RK4 on (orientation, position, q, v), the quaternion renormalised
// after each step; far more accurate than the simulator's integrator, so
// energy drift measures the dynamics, not the integration.
struct Deriv {
  Vec4 qdot_quat;
  Vec3 pdot;
  Vec12 qdot;
  dyn::VecV vdot;
};

Deriv derivative(const dyn::RobotModel& m, const dyn::RobotState& s) {
  Deriv d;
  const Quat w(0.0, s.omega_body.x(), s.omega_body.y(), s.omega_body.z());
  d.qdot_quat = 0.5 * (s.orientation * w).coeffs();
  d.pdot = s.orientation * s.v_body;
  d.qdot = s.qd;
  hil::forwardDynamics(m, s, Vec12::Zero(), nullptr, d.vdot);
  return d;
}

dyn::RobotState advance(const dyn::RobotState& s, const Deriv& d, double h) {
  dyn::RobotState o = s;
  o.orientation.coeffs() = s.orientation.coeffs() + h * d.qdot_quat;
  o.orientation.normalize();
  o.position += h * d.pdot;
  o.q += h * d.qdot;
  o.omega_body += h * d.vdot.head<3>();
  o.v_body += h * d.vdot.segment<3>(3);
  o.qd += h * d.vdot.tail<12>();
  return o;
}

void rk4Step(const dyn::RobotModel& m, dyn::RobotState& s, double h) {
  const Deriv k1 = derivative(m, s);
  const Deriv k2 = derivative(m, advance(s, k1, h / 2));
  const Deriv k3 = derivative(m, advance(s, k2, h / 2));
  const Deriv k4 = derivative(m, advance(s, k3, h));
  Deriv k;
  k.qdot_quat = (k1.qdot_quat + 2 * k2.qdot_quat + 2 * k3.qdot_quat + k4.qdot_quat) / 6;
  k.pdot = (k1.pdot + 2 * k2.pdot + 2 * k3.pdot + k4.pdot) / 6;
  k.qdot = (k1.qdot + 2 * k2.qdot + 2 * k3.qdot + k4.qdot) / 6;
  k.vdot = (k1.vdot + 2 * k2.vdot + 2 * k3.vdot + k4.vdot) / 6;
  s = advance(s, k, h);
}

dyn::RobotState flightState(int seed) {
  std::mt19937 rng(seed);
  return dyntest::randomState(rng, 0.5);  // tumbling, legs swinging at up to 2.5 rad/s
}

}  // namespace

TEST(Conservation, MomentumIsConservedWithTheSimulatorIntegrator) {
  // Zero gravity, zero torques: no external wrench, so the spatial momentum
  // about the world origin is constant. The semi-implicit Euler step is
  // first order, so its drift over 1 s scales with dt: with dt = 1e-4 it
  // must stay below 1e-3 of the momentum's magnitude, and halving dt must
  // roughly halve it (the error is the integrator's, not a modelling bias).
  dyn::RobotModel m;
  m.setGravity(0.0);
  for (int seed : {21, 22, 23}) {
    double drift[2];
    for (int pass = 0; pass < 2; ++pass) {
      const double dt = pass == 0 ? 2e-4 : 1e-4;
      dyn::RobotState s = flightState(seed);
      const Vec6 h0 = m.spatialMomentumWorld(s);
      double worst = 0.0;
      dyn::VecV vdot;
      for (int i = 0; i < int(1.0 / dt + 0.5); ++i) {
        hil::forwardDynamics(m, s, Vec12::Zero(), nullptr, vdot);
        hil::integrate(s, vdot, dt);
        worst = std::max(worst, (m.spatialMomentumWorld(s) - h0).norm());
      }
      drift[pass] = worst / h0.norm();
    }
    std::printf("  momentum drift (semi-implicit Euler, 1 s): dt 2e-4 %.3g, dt 1e-4 %.3g (relative)\n", drift[0], drift[1]);
    EXPECT_LT(drift[1], 1e-3) << "seed " << seed;
    EXPECT_LT(drift[1], 0.7 * drift[0]) << "seed " << seed << " drift " << drift[0] << " " << drift[1];
  }
}

TEST(Conservation, MomentumIsConservedToRoundoffWithRk4) {
  dyn::RobotModel m;
  m.setGravity(0.0);
  dyn::RobotState s = flightState(24);
  const Vec6 h0 = m.spatialMomentumWorld(s);
  for (int i = 0; i < 1000; ++i) rk4Step(m, s, 1e-3);
  std::printf("  momentum drift (RK4 dt 1e-3, 1 s): %.3g relative\n", (m.spatialMomentumWorld(s) - h0).norm() / h0.norm());
  EXPECT_LT((m.spatialMomentumWorld(s) - h0).norm(), 1e-7 * h0.norm());
}

TEST(Conservation, EnergyIsConservedInFreeFlightWithGravity) {
  // Gravity on, no torques, no damping: T + V is constant. RK4 with
  // dt = 1e-3 has a local error ~dt^5; over 1 s the drift must stay below
  // 1e-7 of the initial kinetic energy (measured 1e-11..1e-10 J here).
  const dyn::RobotModel m;
  for (int seed : {31, 32, 33}) {
    dyn::RobotState s = flightState(seed);
    const double T0 = m.kineticEnergy(s);
    const double E0 = T0 + m.potentialEnergy(s);
    double worst = 0.0;
    for (int i = 0; i < 1000; ++i) {
      rk4Step(m, s, 1e-3);
      worst = std::max(worst, std::abs(m.kineticEnergy(s) + m.potentialEnergy(s) - E0));
    }
    std::printf("  energy drift (RK4 dt 1e-3, 1 s): %.3g J (T0 %.3g J)\n", worst, T0);
    EXPECT_LT(worst, 1e-7 * T0) << "seed " << seed;
    // The robot really fell: 1 s of free fall turns ~M g^2/2 of potential
    // energy into kinetic energy, so a wrong (missing) gravity cannot pass.
    EXPECT_GT(m.kineticEnergy(s) - T0, 0.4 * m.totalMass() * 9.81 * 9.81);
  }
}

TEST(Conservation, SimulatorIntegratorEnergyDriftIsFirstOrder) {
  // The same flight with hil::integrate. Semi-implicit Euler in uniform
  // gravity alone puts the CoM g dt t / 2 too low after time t, an energy
  // error of M g^2 dt t / 2 (0.044 J at dt = 1e-4, t = 1 s, against ~430 J
  // exchanged between potential and kinetic energy). The drift must stay
  // within twice that figure and halve when dt halves (first order).
  const dyn::RobotModel m;
  for (int seed : {34, 35}) {
    double drift[2];
    for (int pass = 0; pass < 2; ++pass) {
      const double dt = pass == 0 ? 2e-4 : 1e-4;
      dyn::RobotState s = flightState(seed);
      const double E0 = m.kineticEnergy(s) + m.potentialEnergy(s);
      double worst = 0.0;
      dyn::VecV vdot;
      for (int i = 0; i < int(1.0 / dt + 0.5); ++i) {
        hil::forwardDynamics(m, s, Vec12::Zero(), nullptr, vdot);
        hil::integrate(s, vdot, dt);
        worst = std::max(worst, std::abs(m.kineticEnergy(s) + m.potentialEnergy(s) - E0));
      }
      drift[pass] = worst;
    }
    const double predicted = m.totalMass() * 9.81 * 9.81 * 1e-4 * 1.0 / 2;
    std::printf("  energy drift (semi-implicit Euler, 1 s): dt 2e-4 %.3g J, dt 1e-4 %.3g J (predicted CoM part %.3g J)\n",
                drift[0], drift[1], predicted);
    EXPECT_LT(drift[1], 2.0 * predicted) << "seed " << seed;
    EXPECT_GT(drift[1] / drift[0], 0.35) << drift[0] << " " << drift[1];
    EXPECT_LT(drift[1] / drift[0], 0.65) << drift[0] << " " << drift[1];
  }
}

TEST(Integrator, ConstantTwistMatchesTheExactExponentialToFirstOrder) {
  // vdot = 0: the integrator's pose after n steps converges to the exact
  // constant-twist pose as dt -> 0 (quaternion stays unit length).
  std::mt19937 rng(35);
  const dyn::RobotState s0 = dyntest::randomState(rng);
  const dyn::RobotState exact = dyntest::constantTwistState(s0, 0.1);
  double err[2];
  for (int pass = 0; pass < 2; ++pass) {
    const int n = pass == 0 ? 100 : 200;
    dyn::RobotState s = s0;
    for (int i = 0; i < n; ++i) hil::integrate(s, dyn::VecV::Zero(), 0.1 / n);
    EXPECT_NEAR(s.orientation.norm(), 1.0, 1e-14);
    // Orientation: exp of a constant body rate composes exactly.
    EXPECT_LT(s.orientation.angularDistance(exact.orientation), 1e-12);
    EXPECT_LT((s.q - exact.q).norm(), 1e-12);
    err[pass] = (s.position - exact.position).norm();
  }
  EXPECT_LT(err[1], 0.6 * err[0]);
  EXPECT_LT(err[1], 1e-3);
}

TEST(Integrator, VelocitiesFirstThenPositionsWithTheNewVelocities) {
  // One step from rest: the new velocity is dt * vdot and the positions
  // already move by dt^2 * vdot (explicit Euler would not move them).
  dyn::RobotState s;
  dyn::VecV vdot;
  for (int i = 0; i < dyn::kNv; ++i) vdot[i] = 0.1 * (i + 1);
  const double dt = 0.01;
  hil::integrate(s, vdot, dt);
  EXPECT_LT((s.qd - dt * vdot.tail<12>()).norm(), 1e-15);
  EXPECT_LT((s.q - dt * dt * vdot.tail<12>()).norm(), 1e-15);
  EXPECT_LT((s.position - dt * dt * vdot.segment<3>(3)).norm(), 1e-15);
  // Orientation turned by |dt^2 omegadot| about omegadot.
  EXPECT_NEAR(s.orientation.angularDistance(Quat::Identity()), dt * dt * vdot.head<3>().norm(), 1e-15);
}
