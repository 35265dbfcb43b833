// Slow, independent reference solvers for cross-checks (tests and the
// benchmark): a primal active-set method in long double that solves the full
// KKT system with a full-pivot LU at every step, and brute-force enumeration
// of every active set for tiny problems. Neither shares code or method with
// control/qp (which is a dual method with Givens-updated factors).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace qptest {

using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

struct RefResult {
  bool ok = false;
  Eigen::VectorXd x;
  double objective = 0;
  int iterations = 0;
};

// One-sided constraints n'x >= b built from lb <= Ax <= ub.
struct OneSided {
  std::vector<LVec> n;
  std::vector<long double> b;
  std::vector<bool> eq;
};

template <typename MA, typename VB>
OneSided oneSided(const MA& A, const VB& lb, const VB& ub) {
  OneSided c;
  for (long i = 0; i < A.rows(); ++i) {
    LVec a = A.row(i).transpose().template cast<long double>();
    if (lb(i) == ub(i)) { c.n.push_back(a); c.b.push_back(lb(i)); c.eq.push_back(true); continue; }
    if (std::isfinite(lb(i))) { c.n.push_back(a); c.b.push_back(lb(i)); c.eq.push_back(false); }
    if (std::isfinite(ub(i))) { c.n.push_back(-a); c.b.push_back(-(long double)ub(i)); c.eq.push_back(false); }
  }
  return c;
}

// Primal active set from a feasible x0 (Nocedal & Wright, Alg. 16.3).
// Assumes nondegenerate problems (the VMC QP is: at most 3 of a foot's 5
// rows can be active at once).
template <typename MH, typename VG, typename MA, typename VB>
RefResult referenceSolve(const MH& H, const VG& g, const MA& A, const VB& lb, const VB& ub,
                         const Eigen::VectorXd& x0) {
  const long n = H.rows();
  const OneSided c = oneSided(A, lb, ub);
  const LMat Hl = H.template cast<long double>();
  const LVec gl = g.template cast<long double>();
  LVec x = x0.cast<long double>();
  std::vector<int> W;
  for (size_t k = 0; k < c.n.size(); ++k) if (c.eq[k]) W.push_back(int(k));
  RefResult res;
  for (int it = 0; it < 500; ++it) {
    res.iterations = it;
    const long w = long(W.size());
    LMat K = LMat::Zero(n + w, n + w);
    K.topLeftCorner(n, n) = Hl;
    for (long k = 0; k < w; ++k) { K.block(0, n + k, n, 1) = -c.n[W[k]]; K.block(n + k, 0, 1, n) = -c.n[W[k]].transpose(); }
    LVec rhs = LVec::Zero(n + w);
    rhs.head(n) = -(Hl * x + gl);
    const LVec sol = K.fullPivLu().solve(rhs);
    const LVec p = sol.head(n);
    if (p.norm() <= 1e-15L * (1 + x.norm())) {
      // Multipliers of the inequalities in W must be >= 0: H x + g = sum lambda n.
      int worst = -1;
      long double wl = 0;
      for (long k = 0; k < w; ++k)
        if (!c.eq[W[k]] && sol(n + k) < wl) { wl = sol(n + k); worst = int(k); }
      if (worst < 0) break;
      W.erase(W.begin() + worst);
      continue;
    }
    long double alpha = 1;
    int block = -1;
    for (size_t k = 0; k < c.n.size(); ++k) {
      if (std::find(W.begin(), W.end(), int(k)) != W.end()) continue;
      const long double np = c.n[k].dot(p);
      if (np < 0) {
        const long double a = (c.b[k] - c.n[k].dot(x)) / np;
        if (a < alpha) { alpha = a < 0 ? 0 : a; block = int(k); }
      }
    }
    x += alpha * p;
    if (block >= 0) W.push_back(block);
  }
  res.ok = true;
  res.x = x.cast<double>();
  res.objective = double(0.5L * x.dot(Hl * x) + gl.dot(x));
  return res;
}

// Brute force for tiny problems: every row inactive, at lb or at ub; keep the
// feasible candidate with the smallest objective (strict convexity makes it
// the optimum). 3^m KKT solves.
template <typename MH, typename VG, typename MA, typename VB>
RefResult bruteForce(const MH& H, const VG& g, const MA& A, const VB& lb, const VB& ub) {
  const long n = H.rows(), m = A.rows();
  const LMat Hl = H.template cast<long double>();
  const LVec gl = g.template cast<long double>();
  RefResult best;
  long double best_f = std::numeric_limits<long double>::infinity();
  long total = 1;
  for (long i = 0; i < m; ++i) total *= 3;
  for (long code = 0; code < total; ++code) {
    std::vector<std::pair<long, long double>> act;
    long cc = code;
    bool skip = false;
    for (long i = 0; i < m; ++i, cc /= 3) {
      const long s = cc % 3;
      if (s == 1) { if (!std::isfinite(lb(i))) skip = true; else act.push_back({i, lb(i)}); }
      if (s == 2) { if (!std::isfinite(ub(i)) || lb(i) == ub(i)) skip = true; else act.push_back({i, ub(i)}); }
    }
    if (skip || long(act.size()) > n) continue;
    const long w = long(act.size());
    LMat K = LMat::Zero(n + w, n + w);
    K.topLeftCorner(n, n) = Hl;
    LVec rhs = LVec::Zero(n + w);
    rhs.head(n) = -gl;
    for (long k = 0; k < w; ++k) {
      const LVec a = A.row(act[k].first).transpose().template cast<long double>();
      K.block(0, n + k, n, 1) = a;
      K.block(n + k, 0, 1, n) = a.transpose();
      rhs(n + k) = act[k].second;
    }
    Eigen::FullPivLU<LMat> lu(K);
    if (lu.rank() < n + w) continue;  // dependent rows: another subset has the same point
    const LVec x = lu.solve(rhs).head(n);
    bool feas = true;
    for (long i = 0; i < m && feas; ++i) {
      const long double ax = A.row(i).template cast<long double>().dot(x.transpose());
      const long double tol = 1e-12L * (1 + std::fabs(ax));
      if (ax < lb(i) - tol || ax > ub(i) + tol) feas = false;
    }
    if (!feas) continue;
    const long double f = 0.5L * x.dot(Hl * x) + gl.dot(x);
    if (f < best_f) { best_f = f; best.ok = true; best.x = x.cast<double>(); best.objective = double(f); }
  }
  return best;
}

}  // namespace qptest
