// Cost of the built-in model: one 1 ms step() (two 0.5 ms physics steps,
// each 16 contact points + 12 actuators x 4 PD sub-steps + ABA + integrate).
//   model_step            standing robot, all four feet in contact, squatting
//                         up and down once a second (the common case)
//   model_step_fast       the same with physics_dt = 1 ms (one ABA per step)
//   model_step_fallen     limp robot lying on its trunk (CRBA + Cholesky path)
// model_only_real_time_factor = 10 s / wall time of a 10 s standing run
// (includes everything the machine's other load steals);
// model_only_real_time_factor_median = 1 ms / median model_step.
#include <cmath>

#include "hil/sim/robot_simulator.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using namespace omnileap;
using namespace omnileap::hil;

namespace {

ActuatorCommand squatCommand(size_t i) {
  // Hip -0.15 s, knee +0.3 s keeps each foot under its hip: the body moves
  // up and down by a few cm once a second, all feet stay on the ground.
  const double s = std::sin(2.0 * M_PI * double(i) / 1000.0);
  ActuatorCommand c;
  for (int j = 0; j < kNumJoints; ++j) {
    const int k = j % kJointsPerLeg;
    c.joint[j].q_ref = config::kStandJoint[k] + (k == 1 ? -0.15 * s : k == 2 ? 0.3 * s : 0.0);
    c.joint[j].kp = 80.0;
    c.joint[j].kd = 2.0;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("sim", argc, argv);
  static RobotSimulator standing, fallen;
  SimConfig fast_cfg;
  fast_cfg.physics_dt = 1e-3;
  static RobotSimulator fast(fast_cfg);
  standing.resetStanding();
  fast.resetStanding();
  // The fallen robot: dropped limp and given 2 s to come to rest on its trunk.
  {
    dyn::RobotState s;
    for (int j = 0; j < kNumJoints; ++j) s.q[j] = config::kStandJoint[j % kJointsPerLeg];
    s.position = Vec3(0, 0, 0.33);
    fallen.reset(s);
    for (int i = 0; i < 2000; ++i) fallen.step(ActuatorCommand{}, 1e-3);
  }
  static ActuatorCommand cmds[1000];
  for (size_t i = 0; i < 1000; ++i) cmds[i] = squatCommand(i);
  const ActuatorCommand limp{};

  run.instrStage("model_step", [&](size_t i) { standing.step(cmds[i % 1000], 1e-3); });
  run.instrStage("model_step_fast", [&](size_t i) { fast.step(cmds[i % 1000], 1e-3); });
  run.instrStage("model_step_fallen", [&](size_t) { fallen.step(limp, 1e-3); });
  if (run.handleInstrModes()) return 0;

  const size_t n = run.count(20000);
  const bench::Stats st = bench::timeEach(n, [&](size_t i) { standing.step(cmds[i % 1000], 1e-3); });
  run.record("model_step", st);
  run.record("model_step_fast", bench::timeEach(n, [&](size_t i) { fast.step(cmds[i % 1000], 1e-3); }));
  run.record("model_step_fallen", bench::timeEach(n / 4, [&](size_t) { fallen.step(limp, 1e-3); }));

  // Real-time factor of the model alone over 10 s of simulated standing.
  standing.resetStanding();
  const int64_t t0 = bench::nowNs();
  for (size_t i = 0; i < 10000; ++i) standing.step(cmds[i % 1000], 1e-3);
  const int64_t t1 = bench::nowNs();
  bench::doNotOptimize(standing.truth().position);
  run.recordValue("model_only_real_time_factor", 10.0 / (double(t1 - t0) * 1e-9));
  run.recordValue("model_only_real_time_factor_median", 1e6 / st.median_ns);
  if (standing.contacts().body_contact_since_reset || standing.diverged() ||
      fast.contacts().body_contact_since_reset || fast.diverged()) {
    std::fprintf(stderr, "sim_bench: the benchmark robot fell or diverged\n");
    return 1;
  }
  return 0;
}
