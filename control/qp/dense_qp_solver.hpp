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
#include <cstring>
#include <limits>
#include <type_traits>

#include "control/qp/dense_qp.hpp"

// The 4-double vector type below is passed only between always_inline
// helpers, so the ABI note GCC gives for it on targets without AVX is moot.
// Off for this header (push here, pop at its end). On targets without AVX
// GCC 12 also reports the note where it emits the helpers: at the point of
// instantiation in the including file, after the pop; so there (and only
// there) the pop is followed by an ignore for the rest of the including
// file. With AVX (x86-64-v3 and up: the robot's builds) there is no note and
// nothing is left switched off.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace omnileap::qp {

// Plain loops instead of Eigen reductions: GCC 12 warns (-Werror) inside its
// AVX-512 intrinsics when Eigen's wide reductions are inlined.
namespace detail {
// Compile-time loop: f(std::integral_constant<int, I>) for I = B .. E-1, fully
// unrolled so that every index (and every block range below) is a constant.
template <int B, int E, typename F>
__attribute__((always_inline)) inline void staticFor(F&& f) {
  if constexpr (B < E) {
    f(std::integral_constant<int, B>{});
    staticFor<B + 1, E>(f);
  }
}
// Four doubles in one vector register (GCC/Clang vector extension).
typedef double V4 __attribute__((vector_size(32)));
// Rows 4b .. 4b+3 of a column of length N; rows past N read as 0 / not written.
template <int N, int B>
__attribute__((always_inline)) inline V4 loadBlock(const double* col) {
  V4 v = {};
  if constexpr (4 * B + 4 <= N) {
    std::memcpy(&v, col + 4 * B, sizeof v);
  } else {
    for (int r = 0; r < N - 4 * B; ++r) v[r] = col[4 * B + r];
  }
  return v;
}
template <int N, int B>
__attribute__((always_inline)) inline void storeBlock(const V4& v, double* col) {
  if constexpr (4 * B + 4 <= N) {
    std::memcpy(col + 4 * B, &v, sizeof v);
  } else {
    for (int r = 0; r < N - 4 * B; ++r) col[4 * B + r] = v[r];
  }
}
// Lane-wise helpers on V4 (vector ?: and bit operations of the extension).
typedef long long I4 __attribute__((vector_size(32)));
__attribute__((always_inline)) inline V4 absV(V4 v) {
  const I4 mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  return (V4)((I4)v & mask);
}
template <int B>
__attribute__((always_inline)) inline I4 laneIndex() {
  return I4{4 * B, 4 * B + 1, 4 * B + 2, 4 * B + 3};
}
__attribute__((always_inline)) inline V4 splat(double a) { return V4{a, a, a, a}; }
__attribute__((always_inline)) inline bool allLanes(I4 m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
__attribute__((always_inline)) inline bool anyLane(I4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
__attribute__((always_inline)) inline double hmax(V4 v) {
  const double a = v[0] > v[1] ? v[0] : v[1], b = v[2] > v[3] ? v[2] : v[3];
  return a > b ? a : b;
}
__attribute__((always_inline)) inline I4 splat64(long long a) { return I4{a, a, a, a}; }
__attribute__((always_inline)) inline double hmin(V4 v) {
  const double a = v[0] < v[1] ? v[0] : v[1], b = v[2] < v[3] ? v[2] : v[3];
  return a < b ? a : b;
}
__attribute__((always_inline)) inline long long hmin(I4 v) {
  const long long a = v[0] < v[1] ? v[0] : v[1], b = v[2] < v[3] ? v[2] : v[3];
  return a < b ? a : b;
}
// {sum a0, sum a1, sum a2, sum a3}, each summed as (x0 + x1) + (x2 + x3).
__attribute__((always_inline)) inline V4 hsum4(V4 a0, V4 a1, V4 a2, V4 a3) {
  const V4 t0 = __builtin_shuffle(a0, a1, I4{0, 4, 2, 6}) + __builtin_shuffle(a0, a1, I4{1, 5, 3, 7});
  const V4 t1 = __builtin_shuffle(a2, a3, I4{0, 4, 2, 6}) + __builtin_shuffle(a2, a3, I4{1, 5, 3, 7});
  return __builtin_shuffle(t0, t1, I4{0, 1, 4, 5}) + __builtin_shuffle(t0, t1, I4{2, 3, 6, 7});
}
// |v|_inf of an N-vector, in blocks.
template <int N>
__attribute__((always_inline)) inline double maxAbsBlocks(const double* v) {
  constexpr int NB = (N + 3) / 4;
  V4 m = {};
  staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
    const V4 a = absV(loadBlock<N, decltype(bc)::value>(v));
    m = a > m ? a : m;
  });
  return hmax(m);
}
}  // namespace detail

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
  // Warm start from a previous solution (e.g. the last tick's): the rows
  // active in `guess` (y_i > 0: upper bound, y_i < 0: lower bound) are tried
  // first, in row order, and each is added only if it is violated at the
  // current iterate. The dual method may add any violated row, so the answer
  // is the cold solve's optimum whatever the guess (a wrong or infeasible
  // guess costs only its checks and extra steps; rows it misses are found by
  // the usual most-violated search). `guess` may be the same object as `s`.
  QpStatus solve(const QpProblem<N, M>& p, const QpSolution<N, M>& guess, QpSolution<N, M>& s);

  void setMaxIterations(int k) { max_iter_ = k < 0 ? 0 : k; }
  int maxIterations() const { return max_iter_; }

  // Relative tolerances (see README): a row counts as violated when it is off
  // by more than kFeasTol * (|a|_1 |x|_inf + |b|); a new normal is linearly
  // dependent on the active ones when |J2'n| <= kDepTol |J'n|.
  static constexpr double kFeasTol = 1e-12;
  static constexpr double kDepTol = 1e-11;
  // A warm start's guess is rejected when an inequality multiplier comes out
  // below -kWarmTol * max |u| (smaller negatives are rounding, set to 0).
  static constexpr double kWarmTol = 1e-10;
  // True when the last solve(p, guess, s) kept its guess (false: it fell
  // back to a cold start, or there was no guess).
  bool lastWarmStartUsed() const { return warm_used_; }
  // H is rejected when a Cholesky pivot is <= kPdTol * max(diag H).
  static constexpr double kPdTol = 1e-14;
  // A violated row that is linearly dependent on the active set is skipped
  // (not reported as infeasible) when off by at most this, relatively.
  static constexpr double kSkipTol = 1e-9;

 private:
  static constexpr int kM = M > 0 ? M : 1;  // arrays of size zero are not C++
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  QpStatus checkInput(const QpProblem<N, M>& p);  // also fills the per-row blocks and row states
  // L, then J = L^-T and the unconstrained optimum x = -H^-1 g.
  bool factor(const MatN& H, const VecN& g, VecN& x);
  bool factorUnrolled(const MatN& H, const VecN& g, VecN& x, double tol);
  // Sizes up to this are factored by fully unrolled code (compile time grows
  // as N^3; above it, plain loops).
  static constexpr int kUnrollMax = 24;
  void addActive(int row, int8_t side, VecN& d, double d2sq, const VecN& z);
  void dropActive(int k);
  // One add attempt of row i on `side`: partial steps drop rows until the row
  // is added (returns 0), the problem is infeasible (1), iterations run out (2)
  // or the row is skipped as satisfied within rounding (3).
  // forced (warm start): the row is added as if it were an equality (a full
  // step of either sign, no partial steps); a dependent row returns 1.
  int addRow(const QpProblem<N, M>& p, int i, int8_t side, VecN& x, bool forced = false);
  // Most violated inactive row (violation / |a_i|_1), or -1.
  int mostViolated(const QpProblem<N, M>& p, const VecN& x, int8_t& side);
  void finish(const QpProblem<N, M>& p, const VecN& x, QpStatus st, QpSolution<N, M>& s);
  // Shared by both solves: input checks, factorisation, equalities, then
  // the guessed rows (n_guess of them) and the most-violated loop.
  QpStatus run(const QpProblem<N, M>& p, const int* guess_row, const int8_t* guess_side, int n_guess,
               QpSolution<N, M>& s);
  void setState(int i, int8_t st) {
    row_state_[i] = st;
    wb_[i / 4][i % 4] = st == 0 ? inv_l1b_[i / 4][i % 4] : 0.0;
  }
  double l1(int i) const { return l1b_[i / 4][i % 4]; }

  MatN L_, J_, R_;
  MatN J0_;  // warm start: J and x after the factorisation, to restart cold
  VecN x0_;
  // Active set, in order of R's columns.
  int q_ = 0;
  int act_row_[N];
  int8_t act_side_[N];  // +1 lower bound, -1 upper bound, 0 equality
  double u_[N + 1];
  // 1 / R(k, k) (the back substitution multiplies), and 1.0 for active
  // inequalities, 0.0 for equalities and past q (the ratio test's mask).
  double rinv_[N];
  double act_ineq_[N];
  // Rows: state (0 free, +1 active at lb, -1 active at ub, 2 equality active,
  // 3 redundant equality, 4 skipped until x moves) and |a_i|_1.
  int8_t row_state_[kM];
  int n_skipped_ = 0;  // rows in state 4
  // Per-row numbers in blocks of 4 rows (padding rows: l1 0, bounds +-1e300,
  // weight 0, so they never score): |a_i|_1, 1/|a_i|_1 (1 for a zero row),
  // the bounds moved out by the bound part of the feasibility tolerance and
  // clamped to +-1e300 (so no inf - inf), the score weight (1/|a_i|_1 for
  // rows in state 0, else 0).
  static constexpr int MB = (kM + 3) / 4;
  detail::V4 l1b_[MB], inv_l1b_[MB], lbe_[MB], ube_[MB], wb_[MB];
  int iter_ = 0;
  bool warm_used_ = false;
  int max_iter_ = 3 * (N + M);
};


template <int N, int M>
QpStatus DenseQpSolver<N, M>::checkInput(const QpProblem<N, M>& p) {
  using detail::I4;
  using detail::V4;
  // NaN or Inf anywhere makes 0 * value NaN (and |A| row sums non-finite):
  // accumulate in blocks (vector operations, no reduction), test the sums.
  constexpr int NB = (N + 3) / 4;
  V4 acc[NB] = {};
  detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
    acc[decltype(bc)::value] = 0.0 * detail::loadBlock<N, decltype(bc)::value>(p.g.data());
  });
  for (int j = 0; j < N; ++j) {
    detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      acc[b] += 0.0 * detail::loadBlock<N, b>(p.H.data() + N * j);
    });
  }
  I4 finite = acc[0] == 0.0;
  detail::staticFor<1, NB>([&](auto bc) __attribute__((always_inline)) {
    finite &= acc[decltype(bc)::value] == 0.0;
  });
  V4 l1s[MB] = {};  // local: stays in registers
  if constexpr (M > 0) {
    for (int j = 0; j < N; ++j) {
      const double* col = p.A.data() + M * j;
      detail::staticFor<0, MB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        l1s[b] += detail::absV(detail::loadBlock<M, b>(col));
      });
    }
  }
  I4 ordered = finite, impossible = {};
  const V4 inf = detail::splat(kInf), big = detail::splat(1e300);
  detail::staticFor<0, MB>([&](auto bc) __attribute__((always_inline)) {
    constexpr int b = decltype(bc)::value;
    // Padding rows (past M) get lb = -1e300, ub = 1e300: never violated.
    V4 lo = -big, hi = big;
    if constexpr (M > 0) {
      lo = detail::loadBlock<M, b>(p.lb.data());
      hi = detail::loadBlock<M, b>(p.ub.data());
      if constexpr (4 * b + 4 > M) {
        for (int r = M - 4 * b; r < 4; ++r) { lo[r] = -1e300; hi[r] = 1e300; }
      }
    }
    l1b_[b] = l1s[b];
    finite &= l1s[b] < inf;  // false for NaN too
    ordered &= lo <= hi;      // false for NaN or lb > ub
    impossible |= (lo == inf) | (hi == -inf);
    const V4 l1 = l1s[b];
    inv_l1b_[b] = l1 > 0.0 ? 1.0 / (l1 > 0.0 ? l1 : 1.0) : 1.0;
    // Bounds moved out by the bound part of the feasibility tolerance.
    const V4 lo_e = lo - kFeasTol * detail::absV(lo), hi_e = hi + kFeasTol * detail::absV(hi);
    lbe_[b] = lo_e > -big ? lo_e : -big;
    ube_[b] = hi_e < big ? hi_e : big;
    // Padding rows never score.
    if constexpr (4 * b + 4 > M) {
      V4 w = inv_l1b_[b];
      for (int r = M - 4 * b; r < 4; ++r) w[r] = 0.0;
      wb_[b] = w;
    } else {
      wb_[b] = inv_l1b_[b];
    }
  });
  std::memset(row_state_, 0, sizeof row_state_);
  std::memset(u_, 0, sizeof u_);  // read (times r = 0) past q by the block update
  std::memset(act_ineq_, 0, sizeof act_ineq_);
  n_skipped_ = 0;
  if (!detail::allLanes(finite)) return QpStatus::kBadInput;
  if (!detail::allLanes(ordered)) return QpStatus::kBadInput;
  return detail::anyLane(impossible) ? QpStatus::kInfeasible : QpStatus::kOptimal;
}

template <int N, int M>
bool DenseQpSolver<N, M>::factor(const MatN& H, const VecN& g, VecN& x) {
  double max_diag = 0;
  for (int j = 0; j < N; ++j) max_diag = H(j, j) > max_diag ? H(j, j) : max_diag;
  const double tol = kPdTol * max_diag;
  if constexpr (N <= kUnrollMax) {
    return factorUnrolled(H, g, x, tol);
  } else {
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
}

// The same factorisation with every loop unrolled at compile time and the
// triangular zeros skipped in blocks of 4 rows: column k of L is needed only
// from row k on (blocks k/4 ..), column k of J = L^-T is zero below row k
// (blocks .. k/4). Blocks are GCC vector types (4 doubles: one AVX register),
// not Eigen segments, which GCC does not inline at -O2 in this many copies.
template <int N, int M>
bool DenseQpSolver<N, M>::factorUnrolled(const MatN& H, const VecN& g, VecN& x, double tol) {
  using detail::V4;
  constexpr int NB = (N + 3) / 4;
  V4 L[N][NB], J[N][NB];  // column k, block b (rows 4b .. 4b+3); padding rows 0
  double inv_diag[N];
  bool ok = true;
  // Columns are first formed unnormalised, C(:, j) = sqrt(d_j) L(:, j), so
  // that the update of later columns, L(k, j) L(:, j) = C(k, j) / d_j C(:, j),
  // needs only 1 / d_j: the serial chain from one pivot to the next is one
  // division and two multiply-adds; the square roots are off that chain.
  V4 C[N][NB];
  double rd[N];
  detail::staticFor<0, N>([&](auto jc) __attribute__((always_inline)) {
    constexpr int j = decltype(jc)::value;
    constexpr int b0 = j / 4;
    V4 c[NB];
    detail::staticFor<b0, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      c[b] = detail::loadBlock<N, b>(H.data() + N * j);
    });
    detail::staticFor<0, j>([&](auto kc) __attribute__((always_inline)) {
      constexpr int k = decltype(kc)::value;
      const double ljk = C[k][j / 4][j % 4] * rd[k];
      detail::staticFor<b0, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        c[b] -= ljk * C[k][b];
      });
    });
    const double d = c[b0][j % 4];
    ok = ok && d > tol;
    const double dd = d > tol ? d : 1.0;
    rd[j] = 1.0 / dd;
    detail::staticFor<b0, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      C[j][b] = c[b];
    });
  });
  if (!ok) return false;
  detail::staticFor<0, N>([&](auto jc) __attribute__((always_inline)) {
    constexpr int j = decltype(jc)::value;
    const double s = std::sqrt(rd[j]);  // 1 / sqrt(d_j)
    inv_diag[j] = s;
    detail::staticFor<j / 4, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      L[j][b] = C[j][b] * s;
    });
  });
  // J = L^-T column by column (row i of L^-1), y = L^-1 g, x = -J y.
  double y[N];
  V4 xb[NB] = {};
  detail::staticFor<0, N>([&](auto ic) __attribute__((always_inline)) {
    constexpr int i = decltype(ic)::value;
    constexpr int b1 = i / 4 + 1;  // blocks 0 .. b1-1 hold rows 0 .. i
    V4 c[NB] = {};
    c[i / 4][i % 4] = 1.0;
    double yi = g(i);
    detail::staticFor<0, i>([&](auto kc) __attribute__((always_inline)) {
      constexpr int k = decltype(kc)::value;
      const double lik = L[k][i / 4][i % 4];
      yi -= lik * y[k];
      detail::staticFor<0, k / 4 + 1>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        c[b] -= lik * J[k][b];
      });
    });
    const double inv = inv_diag[i];
    const double yv = yi * inv;
    y[i] = yv;
    detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      if constexpr (b < b1) {
        J[i][b] = c[b] * inv;
        xb[b] -= yv * J[i][b];
      } else {
        J[i][b] = V4{};
      }
    });
  });
  detail::staticFor<0, N>([&](auto ic) __attribute__((always_inline)) {
    constexpr int i = decltype(ic)::value;
    detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      detail::storeBlock<N, b>(J[i][b], J_.data() + N * i);
    });
  });
  detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
    constexpr int b = decltype(bc)::value;
    detail::storeBlock<N, b>(xb[b], x.data());
  });
  return true;
}

template <int N, int M>
void DenseQpSolver<N, M>::addActive(int row, int8_t side, VecN& d, double d2sq, const VecN& z) {
  // Householder reflection P = I - beta v v' with v = d2 + alpha e_q maps
  // d2 = J2'n onto -alpha e_q; J2 <- J2 P. J2 v = z + alpha J(:, q).
  using detail::V4;
  constexpr int NB = (N + 3) / 4;
  const double nrm = std::sqrt(d2sq);
  const double alpha = d(q_) >= 0.0 ? nrm : -nrm;
  const double beta = 1.0 / (d2sq + nrm * std::fabs(d(q_)));  // 1 / (nrm (nrm + |d_q|))
  V4 w[NB];
  {
    const V4 a = detail::splat(alpha);
    const double* jq = J_.data() + N * q_;
    detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      w[b] = detail::loadBlock<N, b>(z.data()) + a * detail::loadBlock<N, b>(jq);
    });
  }
  const double cq = beta * (d(q_) + alpha);
  if constexpr (N <= kUnrollMax) {
    // Every column, the coefficient 0 before column q: no loop whose trip
    // count changes with q (its exit branch mispredicts), at the price of
    // q columns rewritten unchanged.
    detail::staticFor<0, N>([&](auto jc) __attribute__((always_inline)) {
      constexpr int j = decltype(jc)::value;
      const double cj = j > q_ ? beta * d(j) : (j == q_ ? cq : 0.0);
      const V4 c = detail::splat(cj);
      double* col = J_.data() + N * j;
      detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        detail::storeBlock<N, b>(detail::loadBlock<N, b>(col) - c * w[b], col);
      });
    });
  } else {
    for (int j = q_; j < N; ++j) {
      const V4 c = detail::splat(j == q_ ? cq : beta * d(j));
      double* col = J_.data() + N * j;
      detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        detail::storeBlock<N, b>(detail::loadBlock<N, b>(col) - c * w[b], col);
      });
    }
  }
  // Column q of R: d(0 .. q-1), -alpha, then exact zeros (the back
  // substitution in addRow relies on the zeros below the diagonal).
  {
    double* rq = R_.data() + N * q_;
    const long long qq = q_;
    detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      const detail::I4 idx = detail::laneIndex<b>();
      const V4 db = (V4)((detail::I4)detail::loadBlock<N, b>(d.data()) & (idx < qq));
      const V4 dq = (V4)((detail::I4)detail::splat(-alpha) & (idx == qq));
      detail::storeBlock<N, b>(db + dq, rq);
    });
  }
  rinv_[q_] = -1.0 / alpha;
  act_row_[q_] = row;
  act_side_[q_] = side;
  act_ineq_[q_] = side != 0 ? 1.0 : 0.0;
  ++q_;
}

template <int N, int M>
void DenseQpSolver<N, M>::dropActive(int l) {
  setState(act_row_[l], 0);
  for (int k = l; k < q_ - 1; ++k) {
    act_row_[k] = act_row_[k + 1];
    act_side_[k] = act_side_[k + 1];
    act_ineq_[k] = act_ineq_[k + 1];
    u_[k] = u_[k + 1];
    R_.col(k) = R_.col(k + 1);  // whole column: keeps the zeros below row k + 1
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
  for (int k = l; k < q_ - 1; ++k) rinv_[k] = 1.0 / R_(k, k);
  act_ineq_[q_ - 1] = 0.0;
  --q_;
}

template <int N, int M>
int DenseQpSolver<N, M>::addRow(const QpProblem<N, M>& p, int i, int8_t side, VecN& x, bool forced) {
  // Normal n = sgn a_i, constraint n'x >= sgn b.
  const double sgn = side < 0 ? -1.0 : 1.0;
  const double bnd = side < 0 ? p.ub(i) : p.lb(i);
  const double bn = sgn * bnd;
  const bool equality = side == 0;
  // The normal n in blocks of 4 (a dense gather of row i: cheaper, with
  // AVX, than finding the row's nonzeros).
  using detail::V4;
  constexpr int NB = (N + 3) / 4;
  V4 nb[NB];
  detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
    constexpr int b = decltype(bc)::value;
    V4 v = {};
    detail::staticFor<0, (4 * b + 4 <= N ? 4 : N - 4 * b)>([&](auto lc) __attribute__((always_inline)) {
      constexpr int l = decltype(lc)::value;
      v[l] = p.A(i, 4 * b + l);
    });
    nb[b] = sgn * v;
  });
  double u_new = 0;
  VecN d, z;
  double r[N];
  bool first = true;
  for (;;) {
    // d = J'n (one dot product per column of J, four at a time); slack of
    // the row at x.
    detail::staticFor<0, NB>([&](auto dbc) __attribute__((always_inline)) {
      constexpr int db = decltype(dbc)::value;
      V4 acc[4];
      detail::staticFor<0, 4>([&](auto lc) __attribute__((always_inline)) {
        constexpr int j = 4 * db + decltype(lc)::value;
        if constexpr (j < N) {
          const double* col = J_.data() + N * j;
          V4 a = nb[0] * detail::loadBlock<N, 0>(col);
          detail::staticFor<1, NB>([&](auto bc) __attribute__((always_inline)) {
            constexpr int b = decltype(bc)::value;
            a += nb[b] * detail::loadBlock<N, b>(col);
          });
          acc[decltype(lc)::value] = a;
        } else {
          acc[decltype(lc)::value] = V4{};
        }
      });
      detail::storeBlock<N, db>(detail::hsum4(acc[0], acc[1], acc[2], acc[3]), d.data());
    });
    double nx;
    {
      V4 acc = nb[0] * detail::loadBlock<N, 0>(x.data());
      detail::staticFor<1, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        acc += nb[b] * detail::loadBlock<N, b>(x.data());
      });
      nx = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
    const double slack = nx - bn;  // < 0: violated
    // Primal direction z = J2 d2 and its curvature n'z = |d2|^2; d1 = the
    // first q entries of d, d2 the rest (lanes split by a mask).
    double d2sq, d1sq;
    {
      V4 s1 = {}, s2 = {};
      detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int kb = decltype(bc)::value;
        const V4 db = detail::loadBlock<N, kb>(d.data());
        const detail::I4 in2 = detail::laneIndex<kb>() >= (long long)(q_);
        const V4 d2b = (V4)((detail::I4)db & in2), d1b = db - d2b;
        s1 += d1b * d1b;
        s2 += d2b * d2b;
      });
      d1sq = (s1[0] + s1[1]) + (s1[2] + s1[3]);
      d2sq = (s2[0] + s2[1]) + (s2[2] + s2[3]);
      // Two partial sums (alternate columns): half the serial chain.
      V4 zb[NB] = {}, zb2[NB] = {};
      if constexpr (N <= kUnrollMax) {
        // Every column, d_j masked to 0 before q (no q-dependent loop exit).
        detail::staticFor<0, N>([&](auto jc) __attribute__((always_inline)) {
          constexpr int jj = decltype(jc)::value;
          const V4 dj = detail::splat(jj >= q_ ? d(jj) : 0.0);
          const double* col = J_.data() + N * jj;
          detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
            constexpr int kb = decltype(bc)::value;
            if constexpr (jj % 2 == 0) zb[kb] += dj * detail::loadBlock<N, kb>(col);
            else zb2[kb] += dj * detail::loadBlock<N, kb>(col);
          });
        });
      }
      int j = N <= kUnrollMax ? N : q_;
      for (; j + 1 < N; j += 2) {
        const V4 dj = detail::splat(d(j)), dj1 = detail::splat(d(j + 1));
        const double* col = J_.data() + N * j;
        detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
          constexpr int kb = decltype(bc)::value;
          zb[kb] += dj * detail::loadBlock<N, kb>(col);
          zb2[kb] += dj1 * detail::loadBlock<N, kb>(col + N);
        });
      }
      if (j < N) {
        const V4 dj = detail::splat(d(j));
        const double* col = J_.data() + N * j;
        detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
          constexpr int kb = decltype(bc)::value;
          zb[kb] += dj * detail::loadBlock<N, kb>(col);
        });
      }
      detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int kb = decltype(bc)::value;
        detail::storeBlock<N, kb>(zb[kb] + zb2[kb], z.data());
      });
    }
    const bool dependent = d2sq <= kDepTol * kDepTol * (d1sq + d2sq);
    if (forced && dependent) return 1;
    if (dependent && first && !equality) {
      // Dependent on the active rows and violated only by rounding (a
      // degenerate vertex): skip the row until x moves instead of trading
      // multipliers or declaring the problem infeasible. Only before any
      // partial step: later, the row carries a multiplier.
      const double tol = kSkipTol * (l1(i) * detail::maxAbsBlocks<N>(x.data()) + std::fabs(bnd));
      if (-slack <= tol) { setState(i, 4); ++n_skipped_; return 3; }
    }
    first = false;
    if (equality && dependent) {
      // A row in the span of the active equalities: redundant or contradictory.
      const double tol = kFeasTol * (l1(i) * detail::maxAbsBlocks<N>(x.data()) + std::fabs(bnd));
      if (std::fabs(slack) <= tol) { setState(i, 3); return 0; }
      return 1;
    }
    // Dual direction r = R^-1 d1: back substitution by columns (column k of
    // R is exactly zero below row k, so a whole-column update leaves the
    // finished entries r(k+1 ..) unchanged; r(k) is set after it). The same
    // loop does the ratio test for the partial step: the largest step
    // keeping the active inequality multipliers >= 0, t1 = min u_k / r_k over
    // r_k > 0, the least such k on ties (selects, not branches: the sign of
    // r_k is data).
    double t1 = kInf;
    int l = -1;
    {
      V4 rb[NB];
      const long long qq = q_;
      detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int kb = decltype(bc)::value;
        rb[kb] = (V4)((detail::I4)detail::loadBlock<N, kb>(d.data()) & (detail::laneIndex<kb>() < qq));
      });
      // r(k) goes to the scalar array, not back into rb: a scalar store
      // into a block that the next update reloads whole would stall the
      // store-to-load forwarding on every k.
      detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
        detail::storeBlock<N, decltype(bc)::value>(V4{}, r);
      });
      for (int k = q_ - 1; k >= 0; --k) {
        const double rk = rb[k / 4][k % 4] * rinv_[k];
        r[k] = rk;
        const V4 rv = detail::splat(rk);
        const double* col = R_.data() + N * k;
        detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
          constexpr int kb = decltype(bc)::value;
          rb[kb] -= rv * detail::loadBlock<N, kb>(col);
        });
        const bool cand = !forced && act_ineq_[k] > 0.0 && rk > 0.0;
        const double tk = u_[k] / (cand ? rk : 1.0);
        const bool better = cand && tk <= t1;
        t1 = better ? tk : t1;
        l = better ? k : l;
      }
    }
    const double t2 = dependent ? kInf : -slack / d2sq;
    if (t1 == kInf && t2 == kInf) return 1;
    if (iter_ >= max_iter_) return 2;
    ++iter_;
    const double t = t2 <= t1 ? t2 : t1;
    if (!dependent) x += t * z;
    {
      // r is 0 from row q on, so whole blocks leave u(q ..) unchanged.
      const V4 tv = detail::splat(t);
      detail::staticFor<0, NB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        detail::storeBlock<N, b>(detail::loadBlock<N, b>(u_) - tv * detail::loadBlock<N, b>(r), u_);
      });
    }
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
  using detail::V4;
  if constexpr (M == 0) {
    return -1;
  } else {
    // Block arithmetic (vectorised, no branches): a row's score is its
    // violation beyond the tolerance kFeasTol (|a|_1 |x|_inf + |b|), divided
    // by |a|_1 so that scaled copies of a row rank alike; 0 when satisfied or
    // not free. pos(v) = v + |v| is twice the positive part.
    // Two partial sums (even / odd columns) halve the serial multiply-add
    // chain of each block.
    V4 ax[MB] = {}, ax2[MB] = {};  // local: stay in registers
    auto column = [&](int j, V4* acc) __attribute__((always_inline)) {
      const V4 xj = detail::splat(x(j));
      const double* col = p.A.data() + M * j;
      detail::staticFor<0, MB>([&](auto bc) __attribute__((always_inline)) {
        constexpr int b = decltype(bc)::value;
        acc[b] += xj * detail::loadBlock<M, b>(col);
      });
    };
    if constexpr (N <= kUnrollMax) {
      detail::staticFor<0, N>([&](auto jc) __attribute__((always_inline)) {
        constexpr int j = decltype(jc)::value;
        column(j, j % 2 == 0 ? ax : ax2);
      });
    } else {
      for (int j = 0; j < N; ++j) column(j, j % 2 == 0 ? ax : ax2);
    }
    detail::staticFor<0, MB>([&](auto bc) __attribute__((always_inline)) {
      ax[decltype(bc)::value] += ax2[decltype(bc)::value];
    });
    const double tx = kFeasTol * detail::maxAbsBlocks<N>(x.data());
    V4 score[MB];
    V4 vmax = {};
    detail::staticFor<0, MB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      const V4 t = tx * l1b_[b];
      const V4 lo = lbe_[b] - ax[b] - t;
      const V4 hi = ax[b] - ube_[b] - t;
      const V4 sc = ((lo + detail::absV(lo)) + (hi + detail::absV(hi))) * wb_[b];
      score[b] = sc;
      vmax = sc > vmax ? sc : vmax;
    });
    const double best_v = detail::hmax(vmax);
    if (!(best_v > 0.0)) return -1;
    // The first row with the largest score (padding rows score 0), without
    // a data-dependent loop: the least index among the lanes equal to best_v.
    detail::I4 imin = detail::splat64(4 * MB);
    const V4 bv = detail::splat(best_v);
    detail::staticFor<0, MB>([&](auto bc) __attribute__((always_inline)) {
      constexpr int b = decltype(bc)::value;
      const detail::I4 cand = score[b] == bv ? detail::laneIndex<b>() : detail::splat64(4 * MB);
      imin = cand < imin ? cand : imin;
    });
    const int best = int(detail::hmin(imin));
    side = ax[best / 4][best % 4] < p.lb(best) ? int8_t(1) : int8_t(-1);
    return best;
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
  // 1/2 x'Hx + g'x with H x formed column by column.
  VecN hx = VecN::Zero();
  for (int j = 0; j < N; ++j) hx += x(j) * p.H.col(j);
  double obj = 0;
  for (int j = 0; j < N; ++j) obj += x(j) * (0.5 * hx(j) + p.g(j));
  s.objective = obj;
}

template <int N, int M>
QpStatus DenseQpSolver<N, M>::run(const QpProblem<N, M>& p, const int* guess_row, const int8_t* guess_side,
                                  int n_guess, QpSolution<N, M>& s) {
  iter_ = 0;
  q_ = 0;
  warm_used_ = false;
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
  // After each successful addition, rows skipped as degenerate (state 4)
  // become candidates again.
  auto clearSkipped = [&]() {
    if (n_skipped_ > 0) {
      for (int i = 0; i < M; ++i)
        if (row_state_[i] == 4) setState(i, 0);
      n_skipped_ = 0;
    }
  };
  if (n_guess > 0) {
    // Warm start: the guessed rows are added as equalities (full steps of
    // either sign), which leaves x the optimum with all of them active.
    // If every inequality multiplier is then >= 0 the iterate is dual
    // feasible and the usual loop continues from it (the answer is the
    // optimum, as from a cold start). Otherwise (or on a dependent row) the
    // guess is wrong: back to the state after the equalities, a cold start.
    const bool snap = q_ == 0;  // cheap restore: J and x only
    if (snap) { J0_ = J_; x0_ = x; }
    bool ok = true;
    int k = 0;
    for (; k < n_guess && ok; ++k) {
      const int i = guess_row[k];
      const int8_t side = guess_side[k];
      if (row_state_[i] != 0) continue;  // an equality, or listed twice
      if (side > 0 ? !(p.lb(i) > -kInf) : !(p.ub(i) < kInf)) { ok = false; break; }
      ok = addRow(p, i, side, x, true) == 0;
    }
    if (ok) {
      double umax = 0;
      for (int a = 0; a < q_; ++a) umax = std::fabs(u_[a]) > umax ? std::fabs(u_[a]) : umax;
      const double tol = kWarmTol * umax;
      for (int a = 0; a < q_ && ok; ++a) ok = act_side_[a] == 0 || u_[a] >= -tol;
      if (ok)
        for (int a = 0; a < q_; ++a) u_[a] = act_side_[a] != 0 && u_[a] < 0.0 ? 0.0 : u_[a];
    }
    warm_used_ = ok;
    if (!ok) {
      if (!snap) return run(p, nullptr, nullptr, 0, s);
      for (int a = 0; a < q_; ++a) setState(act_row_[a], 0);
      q_ = 0;
      J_ = J0_;
      x = x0_;
      std::memset(u_, 0, sizeof u_);
      std::memset(act_ineq_, 0, sizeof act_ineq_);
      clearSkipped();
    }
  }
  for (;;) {
    int8_t side = 0;
    const int best = mostViolated(p, x, side);
    if (best < 0) break;
    const int rc = addRow(p, best, side, x);
    if (rc == 3) continue;
    if (rc == 0) {
      clearSkipped();
    } else {
      finish(p, x, rc == 1 ? QpStatus::kInfeasible : QpStatus::kIterationLimit, s);
      return s.status;
    }
  }
  finish(p, x, QpStatus::kOptimal, s);
  return s.status;
}

template <int N, int M>
QpStatus DenseQpSolver<N, M>::solve(const QpProblem<N, M>& p, QpSolution<N, M>& s) {
  return run(p, nullptr, nullptr, 0, s);
}

template <int N, int M>
QpStatus DenseQpSolver<N, M>::solve(const QpProblem<N, M>& p, const QpSolution<N, M>& guess,
                                    QpSolution<N, M>& s) {
  // Copied first: guess may alias s. Non-finite or zero multipliers are no guess.
  int row[kM];
  int8_t side[kM];
  int n = 0;
  for (int i = 0; i < M; ++i) {
    const double y = guess.y(i);
    if (y > 0.0) { row[n] = i; side[n++] = -1; }
    else if (y < 0.0) { row[n] = i; side[n++] = 1; }
  }
  return run(p, row, side, n, s);
}

}  // namespace omnileap::qp

#pragma GCC diagnostic pop
#if !defined(__AVX__)
#pragma GCC diagnostic ignored "-Wpsabi"  // see the comment at the push
#endif
