// DenseQpSolver<N, M>: Goldfarb-Idnani dual active-set method, fixed size.
// Included by control/qp/dense_qp.hpp; include that file, not this one.
//
// Notation (Goldfarb & Idnani 1983). Every active row k has a normal
// n_k = s_k a_k (s_k = +1 at the lower bound or an equality, -1 at the upper
// bound) and reads n_k'x >= b_k. With H = L L', the solver keeps
//   J = L^-T Q   (J J' = H^-1, updated by Givens rotations, never refactored)
//   J1' N_act = R  (upper triangular, q x q),  J2 = the last N - q columns of J
// so the primal step of a new normal n is z = J2 J2' n and the change of the
// active multipliers is r = R^-1 J1' n. The iterate is always dual feasible
// (multipliers of active inequalities >= 0); each step adds the most
// violated row or removes the row whose multiplier would turn negative.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

#include "control/qp/dense_qp.hpp"

namespace omnileap::qp {

template <int N, int M>
class DenseQpSolver {
  static_assert(N >= 1, "a QP needs at least one variable");
  static_assert(M >= 0, "negative row count");

 public:
  using MatN = Eigen::Matrix<double, N, N>;
  using VecN = Eigen::Matrix<double, N, 1>;

  // Cold solve. Returns s.status. On kInfeasible / kBadInput, x = 0 and y = 0;
  // on kIterationLimit, x is the last (dual-feasible, primal-infeasible) iterate.
  QpStatus solve(const QpProblem<N, M>& p, QpSolution<N, M>& s);

  void setMaxIterations(int k) { max_iter_ = k < 0 ? 0 : k; }
  int maxIterations() const { return max_iter_; }

  // Relative tolerances (see README): a row counts as violated when it is off
  // by more than kFeasTol * (|a|_1 |x|_inf + |b|); a new normal is linearly
  // dependent on the active ones when |J2'n| <= kDepTol |J'n|.
  static constexpr double kFeasTol = 1e-12;
  static constexpr double kDepTol = 1e-11;
  // H is rejected when a Cholesky pivot is <= kPdTol * max(diag H).
  static constexpr double kPdTol = 1e-14;
  // A violated row that is linearly dependent on the active set is skipped
  // (not reported as infeasible) when off by at most this, relatively.
  static constexpr double kSkipTol = 1e-9;

 private:
  static constexpr int kM = M > 0 ? M : 1;  // arrays of size zero are not C++
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  bool factor(const MatN& H);                              // L, then J = L^-T
  bool validate(const QpProblem<N, M>& p) const;           // finite, lb <= ub
  void loadRows(const QpProblem<N, M>& p);                 // sparsity of each row
  double rowDot(int i, const VecN& x) const;               // a_i' x over nonzeros
  void normalTimesJ(int i, double sgn, VecN& d) const;     // d = J' (sgn a_i)
  bool addActive(int row, int8_t side, VecN& d);           // Givens on J, new R column
  void dropActive(int k);                                  // remove k, restore R
  // One add attempt of row i on `side`: partial steps drop rows until the row
  // is added (returns 0), the problem is infeasible (1), iterations run out (2)
  // or the row is skipped as satisfied within rounding (3).
  int addRow(int i, int8_t side, double b, VecN& x);
  void finish(const QpProblem<N, M>& p, const VecN& x, QpStatus st, QpSolution<N, M>& s);

  MatN L_, J_, R_;
  // Active set, in order of R's columns.
  int q_ = 0;
  int act_row_[N];
  int8_t act_side_[N];  // +1 lower bound, -1 upper bound, 0 equality
  double u_[N + 1];
  // Rows: state (0 free, +1 active at lb, -1 active at ub, 2 equality active,
  // 3 redundant equality, 4 skipped until x moves) and nonzeros.
  int8_t row_state_[kM];
  int nnz_[kM];
  int nz_col_[kM][N];
  double nz_val_[kM][N];
  double row_l1_[kM];
  int iter_ = 0;
  int max_iter_ = 3 * (N + M);
};

// Plain loops instead of Eigen reductions: GCC 12 warns (-Werror) inside its
// AVX-512 intrinsics when Eigen's wide reductions are inlined.
namespace detail {
template <typename V>
inline double maxAbs(const V& v) {
  double m = 0;
  for (int i = 0; i < int(v.size()); ++i) m = std::fmax(m, std::fabs(v(i)));
  return m;
}
template <typename V>
inline double dot(const V& a, const V& b) {
  double s = 0;
  for (int i = 0; i < int(a.size()); ++i) s += a(i) * b(i);
  return s;
}
template <typename Mat>
inline bool finite(const Mat& m) {
  double acc = 0;  // NaN or Inf anywhere makes the product sum non-finite
  for (int j = 0; j < int(m.cols()); ++j)
    for (int i = 0; i < int(m.rows()); ++i) acc += m(i, j) * 0.0;
  return acc == 0.0;
}
}  // namespace detail

template <int N, int M>
bool DenseQpSolver<N, M>::validate(const QpProblem<N, M>& p) const {
  if (!detail::finite(p.H) || !detail::finite(p.g) || !detail::finite(p.A)) return false;
  for (int i = 0; i < M; ++i) {
    if (std::isnan(p.lb(i)) || std::isnan(p.ub(i)) || p.lb(i) > p.ub(i)) return false;
  }
  return true;
}

template <int N, int M>
bool DenseQpSolver<N, M>::factor(const MatN& H) {
  double max_diag = 0;
  for (int j = 0; j < N; ++j) max_diag = std::fmax(max_diag, std::fabs(H(j, j)));
  const double tol = kPdTol * max_diag;
  // Lower Cholesky factor, column by column.
  for (int j = 0; j < N; ++j) {
    double d = H(j, j);
    for (int k = 0; k < j; ++k) d -= L_(j, k) * L_(j, k);
    if (!(d > tol)) return false;
    const double ljj = std::sqrt(d);
    L_(j, j) = ljj;
    const double inv = 1.0 / ljj;
    for (int i = j + 1; i < N; ++i) {
      double v = H(i, j);
      for (int k = 0; k < j; ++k) v -= L_(i, k) * L_(j, k);
      L_(i, j) = v * inv;
    }
  }
  // J = L^-T: column i of J is row i of L^-1 (upper triangular).
  J_.setZero();
  for (int j = 0; j < N; ++j) {
    J_(j, j) = 1.0 / L_(j, j);
    for (int i = j + 1; i < N; ++i) {
      double v = 0;
      for (int k = j; k < i; ++k) v -= L_(i, k) * J_(j, k);
      J_(j, i) = v / L_(i, i);
    }
  }
  return true;
}

template <int N, int M>
void DenseQpSolver<N, M>::loadRows(const QpProblem<N, M>& p) {
  for (int i = 0; i < M; ++i) {
    int c = 0;
    double l1 = 0;
    for (int j = 0; j < N; ++j) {
      const double v = p.A(i, j);
      if (v != 0.0) {
        nz_col_[i][c] = j;
        nz_val_[i][c] = v;
        ++c;
        l1 += std::fabs(v);
      }
    }
    nnz_[i] = c;
    row_l1_[i] = l1;
    row_state_[i] = 0;
  }
}

template <int N, int M>
double DenseQpSolver<N, M>::rowDot(int i, const VecN& x) const {
  double v = 0;
  for (int k = 0; k < nnz_[i]; ++k) v += nz_val_[i][k] * x(nz_col_[i][k]);
  return v;
}

template <int N, int M>
void DenseQpSolver<N, M>::normalTimesJ(int i, double sgn, VecN& d) const {
  d.setZero();
  for (int k = 0; k < nnz_[i]; ++k) d += (sgn * nz_val_[i][k]) * J_.row(nz_col_[i][k]).transpose();
}

template <int N, int M>
bool DenseQpSolver<N, M>::addActive(int row, int8_t side, VecN& d) {
  // Rotate d(q+1..N-1) into d(q), applying the same rotations to J's columns.
  for (int j = N - 1; j > q_; --j) {
    const double a = d(j - 1), b = d(j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h, sn = b / h;
    d(j - 1) = h;
    d(j) = 0;
    for (int k = 0; k < N; ++k) {
      const double x0 = J_(k, j - 1), x1 = J_(k, j);
      J_(k, j - 1) = c * x0 + sn * x1;
      J_(k, j) = -sn * x0 + c * x1;
    }
  }
  if (std::fabs(d(q_)) <= 0.0) return false;
  for (int k = 0; k <= q_; ++k) R_(k, q_) = d(k);
  act_row_[q_] = row;
  act_side_[q_] = side;
  ++q_;
  return true;
}

template <int N, int M>
void DenseQpSolver<N, M>::dropActive(int l) {
  row_state_[act_row_[l]] = 0;
  for (int k = l; k < q_ - 1; ++k) {
    act_row_[k] = act_row_[k + 1];
    act_side_[k] = act_side_[k + 1];
    u_[k] = u_[k + 1];
    for (int i = 0; i <= k + 1; ++i) R_(i, k) = R_(i, k + 1);
  }
  // R(0..q-1, 0..q-2) is now upper Hessenberg from column l on.
  for (int k = l; k < q_ - 1; ++k) {
    const double a = R_(k, k), b = R_(k + 1, k);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h, sn = b / h;
    R_(k, k) = h;
    R_(k + 1, k) = 0;
    for (int col = k + 1; col < q_ - 1; ++col) {
      const double x0 = R_(k, col), x1 = R_(k + 1, col);
      R_(k, col) = c * x0 + sn * x1;
      R_(k + 1, col) = -sn * x0 + c * x1;
    }
    for (int i = 0; i < N; ++i) {
      const double x0 = J_(i, k), x1 = J_(i, k + 1);
      J_(i, k) = c * x0 + sn * x1;
      J_(i, k + 1) = -sn * x0 + c * x1;
    }
  }
  --q_;
}

template <int N, int M>
int DenseQpSolver<N, M>::addRow(int i, int8_t side, double b, VecN& x) {
  // Normal n = sgn a_i, constraint n'x >= sgn b.
  const double sgn = side < 0 ? -1.0 : 1.0;
  const double bn = sgn * b;
  const bool equality = side == 0;
  double u_new = 0;
  VecN d, z;
  double r[N] = {};
  bool first = true;
  for (;;) {
    normalTimesJ(i, sgn, d);
    // Primal direction z = J2 d2 and its curvature n'z = |d2|^2.
    double d2sq = 0, dsq = 0;
    z.setZero();
    for (int j = 0; j < N; ++j) {
      dsq += d(j) * d(j);
      if (j >= q_) {
        d2sq += d(j) * d(j);
        z += d(j) * J_.col(j);
      }
    }
    const bool dependent = d2sq <= kDepTol * kDepTol * dsq;
    // Dual direction r = R^-1 d1 (back substitution).
    for (int k = q_ - 1; k >= 0; --k) {
      double v = d(k);
      for (int c = k + 1; c < q_; ++c) v -= R_(k, c) * r[c];
      r[k] = v / R_(k, k);
    }
    // Partial step: largest step keeping active inequality multipliers >= 0.
    double t1 = kInf;
    int l = -1;
    for (int k = 0; k < q_; ++k) {
      if (act_side_[k] != 0 && r[k] > 0.0) {
        const double t = u_[k] / r[k];
        if (t < t1) { t1 = t; l = k; }
      }
    }
    const double slack = sgn * rowDot(i, x) - bn;  // < 0: violated
    double t2 = kInf;
    if (!dependent) t2 = -slack / d2sq;
    if (dependent && first && !equality) {
      // Dependent on the active rows and violated only by rounding (a
      // degenerate vertex): skip the row until x moves instead of trading
      // multipliers or declaring the problem infeasible. Only before any
      // partial step: later, the row carries a multiplier.
      const double tol = kSkipTol * (row_l1_[i] * detail::maxAbs(x) + std::fabs(b));
      if (-slack <= tol) { row_state_[i] = 4; return 3; }
    }
    first = false;
    if (equality && dependent) {
      // A row in the span of the active equalities: redundant or contradictory.
      const double tol = kFeasTol * (row_l1_[i] * detail::maxAbs(x) + std::fabs(b));
      if (std::fabs(slack) <= tol) { row_state_[i] = 3; return 0; }
      return 1;
    }
    if (t1 == kInf && t2 == kInf) return 1;
    if (iter_ >= max_iter_) return 2;
    ++iter_;
    const double t = t2 <= t1 ? t2 : t1;
    if (!dependent) x += t * z;
    for (int k = 0; k < q_; ++k) u_[k] -= t * r[k];
    u_new += t;
    if (t2 <= t1) {
      u_[q_] = u_new;
      if (!addActive(i, side, d)) return 1;
      row_state_[i] = equality ? int8_t(2) : side;
      return 0;
    }
    dropActive(l);
  }
}

template <int N, int M>
void DenseQpSolver<N, M>::finish(const QpProblem<N, M>& p, const VecN& x, QpStatus st,
                                 QpSolution<N, M>& s) {
  s.status = st;
  s.iterations = iter_;
  s.y.setZero();
  if (st == QpStatus::kInfeasible || st == QpStatus::kBadInput) {
    s.x.setZero();
    s.objective = 0;
    return;
  }
  s.x = x;
  for (int k = 0; k < q_; ++k) {
    // Rounding can leave a zero multiplier of an inequality at -1e-17: clamp it.
    const double u = act_side_[k] != 0 && u_[k] < 0.0 ? 0.0 : u_[k];
    s.y(act_row_[k]) = act_side_[k] < 0 ? u : -u;
  }
  // 1/2 x'Hx + g'x from the lower triangle of H.
  double quad = 0;
  for (int j = 0; j < N; ++j) {
    double off = 0;
    for (int i = j + 1; i < N; ++i) off += p.H(i, j) * x(i);
    quad += x(j) * (0.5 * p.H(j, j) * x(j) + off);
  }
  s.objective = quad + detail::dot(p.g, x);
}

template <int N, int M>
QpStatus DenseQpSolver<N, M>::solve(const QpProblem<N, M>& p, QpSolution<N, M>& s) {
  iter_ = 0;
  q_ = 0;
  VecN x = VecN::Zero();
  if (!validate(p) || !factor(p.H)) {
    finish(p, x, QpStatus::kBadInput, s);
    return s.status;
  }
  loadRows(p);
  // Rows that no x satisfies.
  for (int i = 0; i < M; ++i) {
    if (p.lb(i) == kInf || p.ub(i) == -kInf) {
      finish(p, x, QpStatus::kInfeasible, s);
      return s.status;
    }
  }
  // Unconstrained optimum x = -J J' g.
  // (Loops, not Eigen products: no dynamic-size kernels for large N.)
  x.setZero();
  for (int j = 0; j < N; ++j) {
    double v = 0;
    for (int k = 0; k < N; ++k) v += J_(k, j) * p.g(k);
    x -= v * J_.col(j);
  }
  // Equalities first: they are never removed.
  for (int i = 0; i < M; ++i) {
    if (p.lb(i) != p.ub(i)) continue;
    const int rc = addRow(i, 0, p.lb(i), x);
    if (rc != 0) {
      finish(p, x, rc == 1 ? QpStatus::kInfeasible : QpStatus::kIterationLimit, s);
      return s.status;
    }
  }
  for (;;) {
    // Most violated inactive row (violation scaled by the row's 1-norm).
    const double xinf = detail::maxAbs(x);
    int best = -1;
    int8_t best_side = 0;
    double best_v = 0;
    for (int i = 0; i < M; ++i) {
      if (row_state_[i] != 0) continue;
      const double ax = rowDot(i, x);
      const double lo = p.lb(i), hi = p.ub(i);
      double v = 0;
      int8_t side = 0;
      if (ax < lo) {
        v = lo - ax;
        side = 1;
        if (v <= kFeasTol * (row_l1_[i] * xinf + std::fabs(lo))) continue;
      } else if (ax > hi) {
        v = ax - hi;
        side = -1;
        if (v <= kFeasTol * (row_l1_[i] * xinf + std::fabs(hi))) continue;
      } else {
        continue;
      }
      v /= row_l1_[i] > 0 ? row_l1_[i] : 1.0;
      if (v > best_v) { best_v = v; best = i; best_side = side; }
    }
    if (best < 0) break;
    const int rc = addRow(best, best_side, best_side > 0 ? p.lb(best) : p.ub(best), x);
    if (rc == 3) continue;
    if (rc == 0) {
      for (int i = 0; i < M; ++i)
        if (row_state_[i] == 4) row_state_[i] = 0;
    } else {
      finish(p, x, rc == 1 ? QpStatus::kInfeasible : QpStatus::kIterationLimit, s);
      return s.status;
    }
  }
  finish(p, x, QpStatus::kOptimal, s);
  return s.status;
}

}  // namespace omnileap::qp
