// DenseQpSolver<N, M>: Goldfarb-Idnani dual active-set method, fixed size.
// Included by control/qp/dense_qp.hpp; include that file, not this one.
//
// Notation (Goldfarb & Idnani 1983). Every active row k has a normal
// n_k = s_k a_k (s_k = +1 at the lower bound or an equality, -1 at the upper
// bound) and reads n_k'x >= b_k. With H = L L', the solver keeps
//   J = L^-T Q   (J J' = H^-1; updated, never refactored)
//   J1' N_act = R  (upper triangular, q x q),  J2 = the last N - q columns of J
// so the primal step of a new normal n is z = J2 J2' n and the change of the
// active multipliers is r = R^-1 J1' n. The iterate is always dual feasible
// (multipliers of active inequalities >= 0); each step adds the most
// violated row or removes the row whose multiplier would turn negative.
//
// Speed (see README): every loop runs over whole fixed-size columns so the
// compiler vectorises it (J, L and A are column-major); an addition
// updates J2 with one Householder reflection built from the step z already
// computed (not N - q Givens rotations); only a removal uses Givens.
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
  using VecM = Eigen::Matrix<double, M, 1>;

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

  QpStatus checkInput(const QpProblem<N, M>& p);  // also fills l1_, inv_l1_, row states
  // L, then J = L^-T and the unconstrained optimum x = -H^-1 g.
  bool factor(const MatN& H, const VecN& g, VecN& x);
  void addActive(int row, int8_t side, VecN& d, double d2sq, const VecN& z);
  void dropActive(int k);
  // One add attempt of row i on `side`: partial steps drop rows until the row
  // is added (returns 0), the problem is infeasible (1), iterations run out (2)
  // or the row is skipped as satisfied within rounding (3).
  int addRow(const QpProblem<N, M>& p, int i, int8_t side, VecN& x);
  // Most violated inactive row (violation / |a_i|_1), or -1.
  int mostViolated(const QpProblem<N, M>& p, const VecN& x, int8_t& side);
  void finish(const QpProblem<N, M>& p, const VecN& x, QpStatus st, QpSolution<N, M>& s);
  void setState(int i, int8_t st) {
    row_state_[i] = st;
    weight_(i) = st == 0 ? inv_l1_(i) : 0.0;
  }

  MatN L_, J_, R_;
  // Active set, in order of R's columns.
  int q_ = 0;
  int act_row_[N];
  int8_t act_side_[N];  // +1 lower bound, -1 upper bound, 0 equality
  double u_[N + 1];
  // Rows: state (0 free, +1 active at lb, -1 active at ub, 2 equality active,
  // 3 redundant equality, 4 skipped until x moves) and |a_i|_1.
  int8_t row_state_[kM];
  VecM l1_, inv_l1_, ax_, score_;
  VecM lb_eff_, ub_eff_;
  VecM weight_;  // 1/|a_i|_1 for rows in state 0, else 0 (masks the scores)
  int iter_ = 0;
  int max_iter_ = 3 * (N + M);
};

// Plain loops instead of Eigen reductions: GCC 12 warns (-Werror) inside its
// AVX-512 intrinsics when Eigen's wide reductions are inlined.
namespace detail {
template <typename V>
inline double maxAbs(const V& v) {
  double m = 0;
  for (int i = 0; i < int(v.size()); ++i) {
    const double a = std::fabs(v(i));
    m = a > m ? a : m;
  }
  return m;
}
}  // namespace detail

template <int N, int M>
QpStatus DenseQpSolver<N, M>::checkInput(const QpProblem<N, M>& p) {
  // NaN or Inf anywhere makes 0 * value NaN (and |A| row sums non-finite):
  // accumulate column-wise (vector operations, no reduction), test the sums.
  VecN acc_n = 0.0 * p.g;
  for (int j = 0; j < N; ++j) acc_n += 0.0 * p.H.col(j);
  l1_.setZero();
  for (int j = 0; j < N; ++j) l1_ += p.A.col(j).cwiseAbs();
  bool finite = true;
  for (int j = 0; j < N; ++j) finite = finite && acc_n(j) == 0.0;
  for (int i = 0; i < M; ++i) finite = finite && l1_(i) < kInf;  // false for NaN too
  if (!finite) return QpStatus::kBadInput;
  bool ordered = true, impossible = false;
  for (int i = 0; i < M; ++i) {
    const double lo = p.lb(i), hi = p.ub(i);
    ordered = ordered && lo <= hi;  // false for NaN or lb > ub
    impossible = impossible || lo == kInf || hi == -kInf;
    row_state_[i] = 0;
  }
  if (!ordered) return QpStatus::kBadInput;
  for (int i = 0; i < M; ++i) {
    inv_l1_(i) = l1_(i) > 0.0 ? 1.0 / l1_(i) : 1.0;
    // Bounds moved out by the bound part of the feasibility tolerance.
    const double lo = p.lb(i) - kFeasTol * std::fabs(p.lb(i)), hi = p.ub(i) + kFeasTol * std::fabs(p.ub(i));
    lb_eff_(i) = lo > -1e300 ? lo : -1e300;
    ub_eff_(i) = hi < 1e300 ? hi : 1e300;
  }
  weight_ = inv_l1_;
  return impossible ? QpStatus::kInfeasible : QpStatus::kOptimal;
}

template <int N, int M>
bool DenseQpSolver<N, M>::factor(const MatN& H, const VecN& g, VecN& x) {
  double max_diag = 0;
  for (int j = 0; j < N; ++j) max_diag = H(j, j) > max_diag ? H(j, j) : max_diag;
  const double tol = kPdTol * max_diag;
  // Left-looking Cholesky on whole columns, accumulated in a local column:
  // entries above the diagonal of L_ are garbage and never read; entries
  // i >= j are exact.
  double inv_diag[N];
  for (int j = 0; j < N; ++j) {
    VecN c = H.col(j);
    for (int k = 0; k < j; ++k) c -= L_(j, k) * L_.col(k);
    const double d = c(j);
    if (!(d > tol)) return false;
    inv_diag[j] = 1.0 / std::sqrt(d);
    L_.col(j) = c * inv_diag[j];
  }
  // J = L^-T: column i of J is row i of L^-1, from L X = I row by row; the
  // same recurrence gives y = L^-1 g = J'g, and x = -J y = -H^-1 g.
  double y[N];
  x.setZero();
  for (int i = 0; i < N; ++i) {
    VecN c = VecN::Unit(i);
    double yi = g(i);
    for (int k = 0; k < i; ++k) {
      const double lik = L_(i, k);
      c -= lik * J_.col(k);
      yi -= lik * y[k];
    }
    J_.col(i) = c * inv_diag[i];
    y[i] = yi * inv_diag[i];
    x -= y[i] * J_.col(i);
  }
  return true;
}

template <int N, int M>
void DenseQpSolver<N, M>::addActive(int row, int8_t side, VecN& d, double d2sq, const VecN& z) {
  // Householder reflection P = I - beta v v' with v = d2 + alpha e_q maps
  // d2 = J2'n onto -alpha e_q; J2 <- J2 P. J2 v = z + alpha J(:, q).
  const double nrm = std::sqrt(d2sq);
  const double alpha = d(q_) >= 0.0 ? nrm : -nrm;
  const double beta = 1.0 / (nrm * (nrm + std::fabs(d(q_))));
  const VecN w = z + alpha * J_.col(q_);
  J_.col(q_) -= (beta * (d(q_) + alpha)) * w;
  for (int j = q_ + 1; j < N; ++j) J_.col(j) -= (beta * d(j)) * w;
  for (int k = 0; k < q_; ++k) R_(k, q_) = d(k);
  R_(q_, q_) = -alpha;
  act_row_[q_] = row;
  act_side_[q_] = side;
  ++q_;
}

template <int N, int M>
void DenseQpSolver<N, M>::dropActive(int l) {
  setState(act_row_[l], 0);
  for (int k = l; k < q_ - 1; ++k) {
    act_row_[k] = act_row_[k + 1];
    act_side_[k] = act_side_[k + 1];
    u_[k] = u_[k + 1];
    for (int i = 0; i <= k + 1; ++i) R_(i, k) = R_(i, k + 1);
  }
  // R(0..q-1, 0..q-2) is now upper Hessenberg from column l on: Givens
  // rotations on rows k, k+1 of R and columns k, k+1 of J restore it.
  for (int k = l; k < q_ - 1; ++k) {
    const double a = R_(k, k), b = R_(k + 1, k);
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h, sn = b / h;
    R_(k, k) = h;
    R_(k + 1, k) = 0;
    for (int col = k + 1; col < q_ - 1; ++col) {
      const double x0 = R_(k, col), x1 = R_(k + 1, col);
      R_(k, col) = c * x0 + sn * x1;
      R_(k + 1, col) = -sn * x0 + c * x1;
    }
    const VecN j0 = J_.col(k);
    J_.col(k) = c * j0 + sn * J_.col(k + 1);
    J_.col(k + 1) = c * J_.col(k + 1) - sn * j0;
  }
  --q_;
}

template <int N, int M>
int DenseQpSolver<N, M>::addRow(const QpProblem<N, M>& p, int i, int8_t side, VecN& x) {
  // Normal n = sgn a_i, constraint n'x >= sgn b.
  const double sgn = side < 0 ? -1.0 : 1.0;
  const double b = side < 0 ? p.ub(i) : p.lb(i);
  const double bn = sgn * b;
  const bool equality = side == 0;
  // The row's nonzeros (rows have 1-3 in the VMC QP), found once.
  int nz_col[N];
  double nz_val[N];
  int nnz = 0;
  for (int k = 0; k < N; ++k) {
    const double a = p.A(i, k);
    nz_col[nnz] = k;
    nz_val[nnz] = sgn * a;
    nnz += a != 0.0 ? 1 : 0;
  }
  double u_new = 0;
  VecN d = VecN::Zero(), z = VecN::Zero();
  double r[N] = {};
  bool first = true;
  for (;;) {
    // d = J'n over the nonzeros of n; slack of the row at x.
    d.setZero();
    double nx = 0;
    for (int t = 0; t < nnz; ++t) {
      d += nz_val[t] * J_.row(nz_col[t]).transpose();
      nx += nz_val[t] * x(nz_col[t]);
    }
    const double slack = nx - bn;  // < 0: violated
    // Primal direction z = J2 d2 and its curvature n'z = |d2|^2.
    double d2sq = 0, d1sq = 0;
    for (int j = 0; j < q_; ++j) d1sq += d(j) * d(j);
    z.setZero();
    for (int j = q_; j < N; ++j) {
      d2sq += d(j) * d(j);
      z += d(j) * J_.col(j);
    }
    const bool dependent = d2sq <= kDepTol * kDepTol * (d1sq + d2sq);
    if (dependent && first && !equality) {
      // Dependent on the active rows and violated only by rounding (a
      // degenerate vertex): skip the row until x moves instead of trading
      // multipliers or declaring the problem infeasible. Only before any
      // partial step: later, the row carries a multiplier.
      const double tol = kSkipTol * (l1_(i) * detail::maxAbs(x) + std::fabs(b));
      if (-slack <= tol) { setState(i, 4); return 3; }
    }
    first = false;
    if (equality && dependent) {
      // A row in the span of the active equalities: redundant or contradictory.
      const double tol = kFeasTol * (l1_(i) * detail::maxAbs(x) + std::fabs(b));
      if (std::fabs(slack) <= tol) { setState(i, 3); return 0; }
      return 1;
    }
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
    const double t2 = dependent ? kInf : -slack / d2sq;
    if (t1 == kInf && t2 == kInf) return 1;
    if (iter_ >= max_iter_) return 2;
    ++iter_;
    const double t = t2 <= t1 ? t2 : t1;
    if (!dependent) x += t * z;
    for (int k = 0; k < q_; ++k) u_[k] -= t * r[k];
    u_new += t;
    if (t2 <= t1) {
      u_[q_] = u_new;
      addActive(i, side, d, d2sq, z);
      setState(i, equality ? int8_t(2) : side);
      return 0;
    }
    dropActive(l);
  }
}

template <int N, int M>
int DenseQpSolver<N, M>::mostViolated(const QpProblem<N, M>& p, const VecN& x, int8_t& side) {
  // Whole-vector arithmetic (vectorised, no branches): a row's score is its
  // violation beyond the tolerance kFeasTol (|a|_1 |x|_inf + |b|), divided
  // by |a|_1 so that scaled copies of a row rank alike; 0 when satisfied or
  // not free. Infinite bounds give -inf - inf = -inf, never NaN.
  ax_.setZero();
  for (int j = 0; j < N; ++j) ax_ += x(j) * p.A.col(j);
  // pos(v) = v + |v| (twice the positive part) instead of max(v, 0): Eigen's
  // max() trips a GCC 12 AVX-512 false warning. Infinite bounds were
  // replaced by +-1e300 in lb_eff_/ub_eff_, so v is never -inf + inf.
  const auto t = (kFeasTol * detail::maxAbs(x)) * l1_.array();
  const auto lo = lb_eff_.array() - ax_.array() - t;
  const auto hi = ax_.array() - ub_eff_.array() - t;
  score_ = ((lo + lo.abs()) + (hi + hi.abs())) * weight_.array();
  int best = -1;
  double best_v = 0;
  for (int i = 0; i < M; ++i) {
    if (score_(i) > best_v) {
      best_v = score_(i);
      best = i;
    }
  }
  if (best >= 0) side = ax_(best) < p.lb(best) ? int8_t(1) : int8_t(-1);
  return best;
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
  // 1/2 x'Hx + g'x with H x formed column by column.
  VecN hx = VecN::Zero();
  for (int j = 0; j < N; ++j) hx += x(j) * p.H.col(j);
  double obj = 0;
  for (int j = 0; j < N; ++j) obj += x(j) * (0.5 * hx(j) + p.g(j));
  s.objective = obj;
}

template <int N, int M>
QpStatus DenseQpSolver<N, M>::solve(const QpProblem<N, M>& p, QpSolution<N, M>& s) {
  iter_ = 0;
  q_ = 0;
  VecN x = VecN::Zero();
  QpStatus st = checkInput(p);
  if (st == QpStatus::kOptimal && !factor(p.H, p.g, x)) st = QpStatus::kBadInput;
  if (st != QpStatus::kOptimal) {
    finish(p, x, st, s);
    return s.status;
  }
  // Equalities first: they are never removed.
  for (int i = 0; i < M; ++i) {
    if (p.lb(i) != p.ub(i)) continue;
    const int rc = addRow(p, i, 0, x);
    if (rc != 0) {
      finish(p, x, rc == 1 ? QpStatus::kInfeasible : QpStatus::kIterationLimit, s);
      return s.status;
    }
  }
  for (;;) {
    int8_t side = 0;
    const int best = mostViolated(p, x, side);
    if (best < 0) break;
    const int rc = addRow(p, best, side, x);
    if (rc == 3) continue;
    if (rc == 0) {
      for (int i = 0; i < M; ++i)
        if (row_state_[i] == 4) setState(i, 0);
    } else {
      finish(p, x, rc == 1 ? QpStatus::kInfeasible : QpStatus::kIterationLimit, s);
      return s.status;
    }
  }
  finish(p, x, QpStatus::kOptimal, s);
  return s.status;
}

}  // namespace omnileap::qp
