// Cost of the whole-body dynamics the simulator and the landing QP call
// every tick: ABA forward dynamics, CRBA mass matrix, RNEA bias forces.
// States are random (tumbling trunk, legs moving) and cycled so the branch
// predictor and caches see a realistic mix.
#include <random>
#include <vector>

#include "control/dynamics/robot_model.hpp"
#include "hil/model/articulated_body.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using namespace omnileap;

namespace {
std::vector<dyn::RobotState> makeStates(size_t n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<dyn::RobotState> v(n);
  for (auto& s : v) {
    s.orientation = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    s.position = Vec3(u(rng), u(rng), 0.3);
    s.omega_body = Vec3(u(rng), u(rng), u(rng));
    s.v_body = Vec3(u(rng), u(rng), u(rng));
    for (int j = 0; j < 12; ++j) {
      s.q[j] = config::kStandJoint[j % 3] + 0.5 * u(rng);
      s.qd[j] = 3.0 * u(rng);
    }
  }
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("sim", argc, argv);
  const dyn::RobotModel model;
  const auto states = makeStates(256);
  const size_t mask = states.size() - 1;
  Vec12 tau = Vec12::Constant(2.0);
  const Vec3 f[4] = {Vec3(0, 0, 20), Vec3(0, 0, 20), Vec3(0, 0, 20), Vec3(0, 0, 20)};
  dyn::VecV vdot, c;
  dyn::MatV H;
  dyn::Mat3V J;

  auto aba = [&](size_t i) {
    hil::forwardDynamics(model, states[i & mask], tau, f, vdot);
    bench::doNotOptimize(vdot);
  };
  auto crba = [&](size_t i) {
    model.massMatrix(states[i & mask], H);
    bench::doNotOptimize(H);
  };
  auto rnea = [&](size_t i) {
    model.biasForces(states[i & mask], c);
    bench::doNotOptimize(c);
  };
  auto jac = [&](size_t i) {
    model.footJacobian(states[i & mask], int(i & 3), J);
    bench::doNotOptimize(J);
  };
  auto both = [&](size_t i) {
    model.massMatrixAndBias(states[i & mask], H, c);
    bench::doNotOptimize(H);
    bench::doNotOptimize(c);
  };
  run.instrStage("forward_dynamics_aba", aba);
  run.instrStage("mass_matrix_crba", crba);
  run.instrStage("bias_forces_rnea", rnea);
  run.instrStage("mass_matrix_and_bias", both);
  run.instrStage("foot_jacobian", jac);
  if (run.handleInstrModes()) return 0;

  const size_t n = run.count(50000);
  for (size_t i = 0; i < 2000; ++i) aba(i), crba(i), rnea(i);  // warm-up
  run.record("forward_dynamics_aba", bench::timeEach(n, aba));
  run.record("mass_matrix_crba", bench::timeEach(n, crba));
  run.record("bias_forces_rnea", bench::timeEach(n, rnea));
  run.record("mass_matrix_and_bias", bench::timeEach(n, both));
  run.record("foot_jacobian", bench::timeEach(n, jac));
  return 0;
}
