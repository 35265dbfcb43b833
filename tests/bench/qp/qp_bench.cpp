// Benchmark of the fixed-size QP solver on the qpbench VMC instances
// (build/bench/vmc_iid.txt, made by tests/bench/qp/rules.mk):
//   qp_solve       cold solve of one instance, including the copy from the
//                  file's dense row-major arrays into QpProblem<12, 20>
//   qp_convert     the copy alone (callgrind figure only)
//   qp_solve_traj  (build/bench/vmc_traj.txt) the same cold solve on the
//                  smooth trajectory file (no warm start yet)
// and the largest force difference to the slow long-double reference solver.
// QP_BENCH_IID / QP_BENCH_TRAJ override the file paths.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "control/qp/dense_qp.hpp"
#include "tests/bench/common/bench_harness.hpp"
#include "tests/unit/qp/reference_qp.hpp"
#include "tools/qp-solve/qp_text.hpp"

using namespace omnileap::qp;
using Problem = QpProblem<12, 20>;

namespace {

constexpr int kN = 12, kM = 20;
constexpr size_t kFields = kN * kN + kN + kM * kN + 2 * kM;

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
    std::vector<double> v;
    v.reserve(kFields);
    for (auto* part : {&q.H, &q.g, &q.A, &q.lb, &q.ub}) v.insert(v.end(), part->begin(), part->end());
    out.push_back(std::move(v));
  }
  return out;
}

// The conversion the timed stage includes.
inline void convert(const double* d, Problem& p) {
  p.H = Eigen::Map<const Eigen::Matrix<double, kN, kN, Eigen::RowMajor>>(d);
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
  if (!traj.empty()) {
    run.instrStage("qp_solve_traj", [&](size_t i) {
      convert(traj[i % traj.size()].data(), p);
      solver.solve(p, s);
      bench::doNotOptimize(s.x);
    });
  }
  if (run.handleInstrModes()) return 0;

  std::printf("qp bench: %zu instances from %s\n", iid.size(), iid_path);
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
  if (!traj.empty()) {
    std::printf("  (%zu trajectory instances from %s)\n", traj.size(), traj_path);
    const auto st = bench::timeEach(run.count(traj.size()), [&](size_t i) {
      convert(traj[i % traj.size()].data(), p);
      solver.solve(p, s);
      bench::doNotOptimize(s.x);
    });
    run.record("qp_solve_traj", st);
  }
  return not_optimal ? 1 : 0;
}
