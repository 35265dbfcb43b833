// Benchmark of the virtual model controller over random Table I-like push
// states (four feet in contact around the stance posture, attitude within
// +-15 deg, references a few cm / deg / tenths of m/s away).
//   vmc_tick          one VirtualModelController::compute (CoM/attitude PD,
//                     kinematics, QP build, QP solve, torques), timed per call
//   vmc_tick_batched  the same, per-call mean over batches of 100
//   vmc_qp_share      the QP solve alone on the problems vmc_tick built
//   vmc_pd_and_build  the VMC's own part before the solve: foot kinematics,
//                     body PD, desired wrench, H and g (batches of 100)
//   planner_plus_vmc  plan::plan on a random Table I request + one evaluate
//                     at a random t + one vmc tick tracking that sample, the
//                     body off the sample by the same tracking error (p, v)
//                     as the vmc_tick states: what the push controller sees
//   planner_plus_vmc_worst_input  the input with the most QP iterations, repeated
//   planner_plus_vmc_min_of_5  every input five times, the fastest kept: its
//                     max is the slowest input's own cost, not preemption
//   planner_plus_vmc_untracked  the same, but the body at an unrelated
//                     random state (tens of cm off the sample): demands far
//                     beyond friction, the solver's hard case
//   vmc_qp_push_cold / vmc_qp_push_warm  the VMC's QPs along whole pushes
//                     (40 planned pushes, every 1 ms tick from t = 0 to take-off,
//                     the body off the sample by a fixed tracking error), solved
//                     cold, and warm-started from the previous tick's answer
//                     (qp::DenseQpSolver::solve(p, guess, s)): what a warm start
//                     inside the VMC would give (the VMC itself solves cold)
// vmc_tick and planner_plus_vmc are registered for callgrind counts.
#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "control/planner/min_jerk_planner.hpp"
#include "control/vmc/virtual_model_controller.hpp"
#include "tests/bench/harness/bench_harness.hpp"
#include "tests/unit/vmc/vmc_test_util.hpp"

using namespace omnileap;
namespace plan = omnileap::plan;

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// Start near standing; take-off state from the Table I box relative to it.
plan::PlanRequest randomRequest(std::mt19937_64& rng, const vmc::VmcInput& in) {
  const auto& k = config::kTakeoff;
  plan::PlanRequest r;
  r.p0 = in.body.p;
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

  vmc_test::Rng gen(20240601);
  std::mt19937_64 rng(7);
  std::vector<vmc::VmcInput> in(n);
  std::vector<plan::PlanRequest> req(n);
  std::vector<double> t_eval(n);
  for (size_t i = 0; i < n; ++i) {
    in[i] = vmc_test::randomInput(gen, 1.0);
    req[i] = randomRequest(rng, in[i]);
  }
  {
    plan::MinJerkTrajectory tr;
    for (size_t i = 0; i < n; ++i) {
      plan::plan(req[i], config::kPlanner, tr);
      t_eval[i] = uniform(rng, 0.0, tr.times.T[3]);
    }
  }

  vmc::VirtualModelController vmc;
  vmc::VmcOutput out;
  auto tick = [&](size_t i) {
    vmc.compute(in[i % n], out);
    bench::doNotOptimize(out.tau);
  };
  plan::MinJerkTrajectory traj;
  plan::TrajectorySample sample;
  vmc::VmcInput tracked;
  // with_tracking_error: the body is off the sample by the random state's
  // tracking error; otherwise it stays at the unrelated random state.
  auto planAndTick = [&](size_t i, bool with_tracking_error) {
    const size_t k = i % n;
    plan::plan(req[k], config::kPlanner, traj);
    plan::evaluate(traj, t_eval[k], sample);
    tracked = in[k];
    tracked.ref.p = sample.p;
    tracked.ref.v = sample.v;
    if (with_tracking_error) {
      tracked.ref.a = sample.a;
      tracked.body.p = sample.p + (in[k].body.p - in[k].ref.p);
      tracked.body.v = sample.v + (in[k].body.v - in[k].ref.v);
    }
    vmc.compute(tracked, out);
    bench::doNotOptimize(out.tau);
  };
  auto plan_and_tick = [&](size_t i) { planAndTick(i, true); };
  auto plan_and_tick_untracked = [&](size_t i) { planAndTick(i, false); };
  run.instrStage("vmc_tick", tick);
  run.instrStage("planner_plus_vmc", plan_and_tick);
  if (run.handleInstrModes()) return 0;

  // Outcome statistics, and the built problems for the QP-alone stage.
  std::vector<vmc::GrfQpProblem> problems;
  problems.reserve(n);
  size_t fallback = 0, bad = 0;
  double iters = 0;
  int max_iters = 0;
  for (size_t i = 0; i < n; ++i) {
    const vmc::VmcStatus s = vmc.compute(in[i], out);
    if (s == vmc::VmcStatus::kQpFallback) ++fallback;
    if (s == vmc::VmcStatus::kBadInput) ++bad;
    iters += out.qp_iterations;
    max_iters = std::max(max_iters, out.qp_iterations);
    problems.push_back(vmc.lastProblem());
  }
  if (bad) {
    std::fprintf(stderr, "vmc rejected %zu of %zu random states as bad input\n", bad, n);
    return 1;
  }
  std::printf("vmc over %zu random push states: %zu QP fallbacks, mean %.2f / max %d QP iterations\n", n,
              fallback, iters / double(n), max_iters);

  run.record("vmc_tick", bench::timeEach(n, tick));
  run.record("vmc_tick_batched", bench::timeBatched(n / 100, 100, tick));
  qp::DenseQpSolver<vmc::kGrfVars, vmc::kGrfRows> solver;
  vmc::GrfQpSolution sol;
  run.record("vmc_qp_share", bench::timeEach(n, [&](size_t i) {
    solver.solve(problems[i % n], sol);
    bench::doNotOptimize(sol.x);
  }));
  {
    const vmc::BodyPdGains gains = vmc::bodyPdGains();
    const vmc::GrfQpWeights w = vmc::grfQpWeights();
    vmc::GrfQpProblem p = problems[0];
    run.record("vmc_pd_and_build", bench::timeBatched(n / 100, 100, [&](size_t i) {
      const vmc::VmcInput& x = in[i % n];
      Vec3 r[4];
      Mat3 J[4];
      for (int leg = 0; leg < 4; ++leg) {
        const kin::LegParams lp = kin::legParams(leg);
        Vec3 pl;
        kin::footPositionAndJacobian(lp, x.q.segment<3>(3 * leg), pl, J[leg]);
        r[leg] = x.body.R * (lp.abad_location + pl);
      }
      const Vec3 a = vmc::comAccelerationRef(gains, x.ref.p, x.ref.v, x.body.p, x.body.v);
      const Vec3 wd = vmc::attitudeAccelerationRef(gains, x.ref.R, x.ref.omega_body, x.body.R,
                                                   x.body.omega_body);
      vmc::setGrfCost(w, x.body.R, r, J, x.contact, vmc::desiredWrench(gains, x.body.R, a, wd), p);
      bench::doNotOptimize(p.g);
    }));
  }
  run.record("planner_plus_vmc", bench::timeEach(n, plan_and_tick));
  run.record("planner_plus_vmc_untracked", bench::timeEach(n, plan_and_tick_untracked));
  auto iterationStats = [&](const char* name, auto&& f) {
    double it = 0;
    int it_max = 0;
    for (size_t i = 0; i < n; ++i) {
      f(i);
      it += out.qp_iterations;
      it_max = std::max(it_max, out.qp_iterations);
    }
    std::printf("%s QPs: mean %.2f / max %d iterations\n", name, it / double(n), it_max);
    run.recordValue(std::string(name) + "_qp_mean_iterations", it / double(n));
    run.recordValue(std::string(name) + "_qp_max_iterations", double(it_max));
  };
  iterationStats("planner_plus_vmc", plan_and_tick);
  {
    // The deterministic worst case: the input with the most QP iterations,
    // repeated. Its median is the cost of the slowest input on an unloaded
    // core; the max of planner_plus_vmc above is set by preemption of the
    // shared machine, not by any input.
    size_t worst = 0;
    int worst_it = -1;
    for (size_t i = 0; i < n; ++i) {
      plan_and_tick(i);
      if (out.qp_iterations > worst_it) {
        worst_it = out.qp_iterations;
        worst = i;
      }
    }
    run.record("planner_plus_vmc_worst_input", bench::timeEach(10000, [&](size_t) { plan_and_tick(worst); }));
  }
  {
    // Every input's own cost: each of the n inputs run five times in a row
    // and the fastest of the five kept. A preemption would have to hit all
    // five runs of one input to show, so the max of this distribution is the
    // slowest input's cost (with its data in cache after the first run),
    // where planner_plus_vmc's max is the machine's.
    std::vector<double> best(n);
    for (size_t i = 0; i < n; ++i) {
      double b = 1e300;
      for (int k = 0; k < 5; ++k) {
        const int64_t t0 = bench::nowNs();
        plan_and_tick(i);
        const int64_t t1 = bench::nowNs();
        b = std::min(b, double(t1 - t0));
      }
      best[i] = b;
    }
    run.record("planner_plus_vmc_min_of_5", bench::summarize(best));
  }
  iterationStats("planner_plus_vmc_untracked", plan_and_tick_untracked);
  {
    // The QPs of consecutive ticks of whole pushes, then cold vs warm solves.
    std::vector<vmc::GrfQpProblem> push;
    vmc::VirtualModelController pv;
    for (size_t k = 0; k < 40 && k < n; ++k) {
      plan::plan(req[k], config::kPlanner, traj);
      pv.reset();
      for (double t = 0; t <= traj.times.T[3]; t += 1e-3) {
        plan::evaluate(traj, t, sample);
        tracked = in[k];
        tracked.ref.p = sample.p;
        tracked.ref.v = sample.v;
        tracked.ref.a = sample.a;
        tracked.body.p = sample.p + (in[k].body.p - in[k].ref.p);
        tracked.body.v = sample.v + (in[k].body.v - in[k].ref.v);
        if (pv.compute(tracked, out) != vmc::VmcStatus::kBadInput) push.push_back(pv.lastProblem());
      }
    }
    vmc::GrfQpSolution sc, sw;
    double max_df = 0, it_c = 0, it_w = 0;
    size_t kept = 0;
    for (const auto& pr : push) {
      solver.solve(pr, sc);
      solver.solve(pr, sw, sw);
      kept += solver.lastWarmStartUsed();
      it_c += sc.iterations;
      it_w += sw.iterations;
      max_df = std::max(max_df, (sc.x - sw.x).cwiseAbs().maxCoeff());
    }
    const double np = double(push.size());
    std::printf("push QPs (%zu ticks): cold mean %.2f / warm mean %.2f iterations, guess kept %.1f %%, max |f_warm - f_cold| %.2e N\n",
                push.size(), it_c / np, it_w / np, 100.0 * double(kept) / np, max_df);
    run.recordValue("vmc_qp_push_mean_iterations_cold", it_c / np);
    run.recordValue("vmc_qp_push_mean_iterations_warm", it_w / np);
    run.recordValue("vmc_qp_push_warm_max_force_diff_N", max_df);
    run.record("vmc_qp_push_cold", bench::timeEach(push.size(), [&](size_t i) {
      solver.solve(push[i], sc);
      bench::doNotOptimize(sc.x);
    }));
    sw = vmc::GrfQpSolution();
    run.record("vmc_qp_push_warm", bench::timeEach(push.size(), [&](size_t i) {
      solver.solve(push[i], sw, sw);
      bench::doNotOptimize(sw.x);
    }));
  }
  run.recordValue("vmc_qp_fallback_fraction", double(fallback) / double(n));
  run.recordValue("vmc_qp_mean_iterations", iters / double(n));
  return 0;
}
