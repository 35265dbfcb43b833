// Benchmark of the fixed-size QP solver on the VMC instances of qp-gen
// (build/bench/vmc_iid.txt, made by tools/qp-gen/rules.mk):
//   qp_solve       cold solve of one instance, including the copy from the
//                  file's dense row-major arrays into QpProblem<12, 20>
//   qp_convert     the copy alone (callgrind figure only)
//   qp_solve_traj  (build/bench/vmc_traj.txt) the same cold solve on the
//                  smooth trajectory file
//   qp_solve_warm  the trajectory file in order, each solve warm-started from
//                  the previous instance's answer (solve(p, guess, s)),
//                  conversion included as in qp_solve
//   qp_solve_l1    qp_solve with the instance's data already in L1 cache
//                  (read, untimed, just before): splits qp_solve's time into
//                  the solve and the instance streaming in from memory
//                  (timing only; its instruction count is qp_solve's)
// and the largest force difference to the slow long-double reference solver.
// QP_BENCH_IID / QP_BENCH_TRAJ override the file paths.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "control/qp/dense_qp.hpp"
#include "tests/bench/harness/bench_harness.hpp"
#include "tests/unit/qp/reference_qp.hpp"
#include "tools/qp-solve/qp_text.hpp"

using namespace omnileap::qp;
using Problem = QpProblem<12, 20>;

namespace {

constexpr int kN = 12, kM = 20;
constexpr size_t kFields = kN * kN + kN + kM * kN + 2 * kM;

// True when every instance's H is exactly symmetric (checked at load):
// then its row-major array is also its column-major one, and the conversion
// copies it as it is instead of transposing (any column-major solver could).
bool g_h_symmetric = true;

// Instances as the file holds them: H, g, A, lb, ub back to back, row major.
std::vector<std::vector<double>> load(const char* path, size_t max_lines) {
  std::vector<std::vector<double>> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line, err;
  qptext::DenseQp q;
  size_t ln = 0;
  while (out.size() < max_lines && std::getline(in, line)) {
    ++ln;
    if (qptext::isSkippable(line)) continue;
    if (!qptext::parseLine(line, q, err) || q.n != kN || q.m != kM) {
      std::fprintf(stderr, "%s:%zu: %s\n", path, ln, err.empty() ? "not a 12x20 problem" : err.c_str());
      std::exit(2);
    }
    for (int r = 0; r < kN; ++r)
      for (int c = 0; c < r; ++c) g_h_symmetric = g_h_symmetric && q.H[size_t(kN * r + c)] == q.H[size_t(kN * c + r)];
    std::vector<double> v;
    v.reserve(kFields);
    for (auto* part : {&q.H, &q.g, &q.A, &q.lb, &q.ub}) v.insert(v.end(), part->begin(), part->end());
    out.push_back(std::move(v));
  }
  return out;
}

// The conversion the timed stage includes.
inline void convert(const double* d, Problem& p) {
  if (g_h_symmetric) p.H = Eigen::Map<const Eigen::Matrix<double, kN, kN>>(d);
  else p.H = Eigen::Map<const Eigen::Matrix<double, kN, kN, Eigen::RowMajor>>(d);
  p.g = Eigen::Map<const Eigen::Matrix<double, kN, 1>>(d + kN * kN);
  p.A = Eigen::Map<const Eigen::Matrix<double, kM, kN, Eigen::RowMajor>>(d + kN * kN + kN);
  p.lb = Eigen::Map<const Eigen::Matrix<double, kM, 1>>(d + kN * kN + kN + kM * kN);
  p.ub = Eigen::Map<const Eigen::Matrix<double, kM, 1>>(d + kN * kN + kN + kM * kN + kM);
}

const char* envOr(const char* name, const char* dflt) {
  const char* v = std::getenv(name);
  return v && *v ? v : dflt;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("control", argc, argv);
  const char* iid_path = envOr("QP_BENCH_IID", "build/bench/vmc_iid.txt");
  const char* traj_path = envOr("QP_BENCH_TRAJ", "build/bench/vmc_traj.txt");
  // Under callgrind (--instr) parsing 41 MB would dominate: 1000 instances do.
  const size_t max_lines = run.instrMode() || run.listing() ? 1000 : size_t(-1);
  const auto iid = load(iid_path, max_lines);
  if (iid.empty()) {
    std::fprintf(stderr, "qp bench: no instances in %s (run make bench, which generates it)\n", iid_path);
    return run.listing() ? 0 : 2;
  }
  const auto traj = load(traj_path, max_lines);
  DenseQpSolver<kN, kM> solver;
  Problem p;
  QpSolution<kN, kM> s;
  run.instrStage("qp_solve", [&](size_t i) {
    convert(iid[i % iid.size()].data(), p);
    solver.solve(p, s);
    bench::doNotOptimize(s.x);
  });
  // The conversion alone, to tell the solver's share of qp_solve.
  run.instrStage("qp_convert", [&](size_t i) {
    convert(iid[i % iid.size()].data(), p);
    bench::doNotOptimize(p);
  });
  QpSolution<kN, kM> sw;  // the warm solves' previous answer (y = 0: no guess at first)
  if (!traj.empty()) {
    run.instrStage("qp_solve_traj", [&](size_t i) {
      convert(traj[i % traj.size()].data(), p);
      solver.solve(p, s);
      bench::doNotOptimize(s.x);
    });
    run.instrStage("qp_solve_warm", [&](size_t i) {
      convert(traj[i % traj.size()].data(), p);
      solver.solve(p, sw, sw);
      bench::doNotOptimize(sw.x);
    });
  }
  if (run.handleInstrModes()) return 0;

  std::printf("qp bench: %zu instances from %s (H %s)\n", iid.size(), iid_path,
              g_h_symmetric ? "exactly symmetric: copied as it is" : "not exactly symmetric: transposed");
  // Correctness over the whole file first (statuses, iterations, reference).
  size_t not_optimal = 0;
  int max_iter = 0;
  double sum_iter = 0, max_df = 0;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(kN);
  for (int f = 0; f < 4; ++f) x0(3 * f + 2) = 5;  // fx = fy = 0, fz = 5: feasible for every instance
  const size_t n_ref = run.count(iid.size());
  for (size_t i = 0; i < iid.size(); ++i) {
    convert(iid[i].data(), p);
    if (solver.solve(p, s) != QpStatus::kOptimal) { ++not_optimal; continue; }
    max_iter = std::max(max_iter, s.iterations);
    sum_iter += s.iterations;
    if (i < n_ref) {
      const auto ref = qptest::referenceSolve(p.H, p.g, p.A, p.lb, p.ub, x0);
      max_df = std::max(max_df, (s.x - Eigen::Matrix<double, kN, 1>(ref.x)).cwiseAbs().maxCoeff());
    }
  }
  run.recordValue("qp_not_optimal", double(not_optimal));
  run.recordValue("qp_mean_iterations", sum_iter / double(iid.size()));
  run.recordValue("qp_max_iterations", double(max_iter));
  run.recordValue("qp_max_force_diff_to_reference_N", max_df);
  std::printf("  max |f - f_ref| over %zu instances: %.3e N (reference: long-double primal active set)\n", n_ref, max_df);

  const size_t n = run.count(iid.size());
  for (int pass = 0; pass < 2; ++pass) {  // first pass warms caches and the CPU clock
    const auto st = bench::timeEach(n, [&](size_t i) {
      convert(iid[i % iid.size()].data(), p);
      solver.solve(p, s);
      bench::doNotOptimize(s.x);
    });
    if (pass == 1) run.record("qp_solve", st);
  }
  {
    // The same solves with the instance read just before (untimed), so that
    // the conversion reads it from L1: the difference to qp_solve is the
    // time the instance's 3.5 KB take to stream in from memory.
    static const double overhead = bench::clockOverheadNs();
    std::vector<double> d;
    d.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      const std::vector<double>& inst = iid[i % iid.size()];
      double sum = 0;
      for (double v : inst) sum += v;
      bench::doNotOptimize(sum);
      const int64_t a = bench::nowNs();
      convert(inst.data(), p);
      solver.solve(p, s);
      bench::doNotOptimize(s.x);
      const int64_t b = bench::nowNs();
      d.push_back(std::max(0.0, double(b - a) - overhead));
    }
    run.record("qp_solve_l1", bench::summarize(d));
  }
  if (!traj.empty()) {
    std::printf("  (%zu trajectory instances from %s)\n", traj.size(), traj_path);
    const auto st = bench::timeEach(run.count(traj.size()), [&](size_t i) {
      convert(traj[i % traj.size()].data(), p);
      solver.solve(p, s);
      bench::doNotOptimize(s.x);
    });
    run.record("qp_solve_traj", st);
    // Warm start along the trajectory: same optimum as cold (checked here on
    // every instance), how often the guess is kept, iterations.
    double max_dxw = 0, it_cold = 0, it_warm = 0;
    size_t kept = 0, warm_not_optimal = 0;
    QpSolution<kN, kM> sc;
    sw = QpSolution<kN, kM>();
    for (size_t i = 0; i < traj.size(); ++i) {
      convert(traj[i].data(), p);
      solver.solve(p, sc);
      if (solver.solve(p, sw, sw) != QpStatus::kOptimal) ++warm_not_optimal;
      kept += solver.lastWarmStartUsed();
      it_cold += sc.iterations;
      it_warm += sw.iterations;
      max_dxw = std::max(max_dxw, (sw.x - sc.x).cwiseAbs().maxCoeff());
    }
    const double nt = double(traj.size());
    run.recordValue("qp_warm_max_force_diff_to_cold_N", max_dxw);
    run.recordValue("qp_warm_guess_kept_fraction", double(kept) / nt);
    run.recordValue("qp_traj_mean_iterations_cold", it_cold / nt);
    run.recordValue("qp_traj_mean_iterations_warm", it_warm / nt);
    not_optimal += warm_not_optimal;
    sw = QpSolution<kN, kM>();
    const auto stw = bench::timeEach(run.count(traj.size()), [&](size_t i) {
      convert(traj[i % traj.size()].data(), p);
      solver.solve(p, sw, sw);
      bench::doNotOptimize(sw.x);
    });
    run.record("qp_solve_warm", stw);
  }
  return not_optimal ? 1 : 0;
}
