// Benchmark of the minimum-jerk planner over random Table I requests.
//   planner_solve          allocateTimes + closed-form solve, one call timed per sample
//   planner_solve_batched  the same, per-call mean of batches of 100 (no clock noise)
//   planner_eval           one evaluate() at a random t of one of 64 trajectories
//                          (cache-resident, as in the control loop), batches of 100
//   planner_eval_cold      the same over all N trajectories (memory-bound)
// Both planner_solve and planner_eval are registered for callgrind counts.
#include <cstdio>
#include <random>
#include <vector>

#include "control/planner/min_jerk_planner.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using omnileap::Vec3;
namespace config = omnileap::config;
namespace plan = omnileap::plan;

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// Random start near standing; take-off from the Table I box relative to it.
plan::PlanRequest randomRequest(std::mt19937_64& rng) {
  const auto& k = config::kTakeoff;
  plan::PlanRequest r;
  r.p0 = Vec3(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, 0.22, 0.32));
  r.v0 = Vec3(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.2, 0.2));
  r.a0 = Vec3(uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0));
  r.p_end = r.p0 + Vec3(uniform(rng, k.p_min.x, k.p_max.x), uniform(rng, k.p_min.y, k.p_max.y),
                        uniform(rng, k.p_min.z, k.p_max.z));
  r.v_end = Vec3(uniform(rng, k.v_min.x, k.v_max.x), uniform(rng, k.v_min.y, k.v_max.y),
                 uniform(rng, k.v_min.z, k.v_max.z));
  r.a_end = Vec3(uniform(rng, k.a_min.x, k.a_max.x), uniform(rng, k.a_min.y, k.a_max.y),
                 uniform(rng, k.a_min.z, k.a_max.z));
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("control", argc, argv);
  const size_t n = run.count(100000);

  std::mt19937_64 rng(42);
  std::vector<plan::PlanRequest> req(n);
  for (auto& r : req) r = randomRequest(rng);
  std::vector<plan::MinJerkTrajectory> traj(n);
  std::vector<double> t_eval(n);
  size_t bad = 0;
  for (size_t i = 0; i < n; ++i) {
    if (plan::plan(req[i], config::kPlanner, traj[i]) != plan::PlanStatus::kOk) ++bad;
    t_eval[i] = uniform(rng, 0.0, traj[i].times.T[3]);
  }
  if (bad) { std::fprintf(stderr, "planner refused %zu of %zu Table I requests\n", bad, n); return 1; }

  plan::MinJerkTrajectory out;
  plan::TrajectorySample sample;
  auto solve = [&](size_t i) {
    plan::plan(req[i % n], config::kPlanner, out);
    bench::doNotOptimize(out);
  };
  // Hot: 64 trajectories (29 KB), call j uses trajectory j & 63 at a random t.
  constexpr size_t kHot = 64;
  std::vector<plan::MinJerkTrajectory> hot(kHot);
  for (size_t k = 0; k < kHot; ++k) hot[k] = traj[k % n];
  std::vector<double> t_hot(n);
  for (size_t j = 0; j < n; ++j) t_hot[j] = uniform(rng, 0.0, hot[j & (kHot - 1)].times.T[3]);
  auto eval = [&](size_t i) {
    const size_t j = i % n;
    plan::evaluate(hot[j & (kHot - 1)], t_hot[j], sample);
    bench::doNotOptimize(sample);
  };
  auto evalCold = [&](size_t i) {
    const size_t j = i % n;
    plan::evaluate(traj[j], t_eval[j], sample);
    bench::doNotOptimize(sample);
  };
  run.instrStage("planner_solve", solve);
  run.instrStage("planner_eval", eval);
  if (run.handleInstrModes()) return 0;

  std::printf("planner: %zu random Table I requests\n", n);
  for (size_t i = 0; i < 2000; ++i) solve(i);  // warm-up
  run.record("planner_solve", bench::timeEach(n, solve));
  run.record("planner_solve_batched", bench::timeBatched(n / 100, 100, solve));
  const size_t batches = n / 100 > 0 ? n / 100 : 1;
  run.record("planner_eval", bench::timeBatched(batches, 100, eval));
  run.record("planner_eval_cold", bench::timeBatched(batches, 100, evalCold));
  return 0;
}
