// Text form of a QP, one problem per line (the format qp-gen writes):
//   n m  H (n*n, row major)  g (n)  A (m*n, row major)  lb (m)  ub (m)
// whitespace separated; "inf" / "-inf" allowed (parsed with strtod, which
// accepts them, unlike istream >>). Used by qp-solve and the QP benchmark.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace qptext {

struct DenseQp {
  int n = 0, m = 0;
  std::vector<double> H, g, A, lb, ub;  // row major
};

// True for lines to skip: blank or starting with '#' (after leading blanks).
inline bool isSkippable(const std::string& line) {
  for (char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return false;
  }
  return true;
}

// The largest problem any caller solves (qp-solve's biggest capacity): the
// sizes are checked against it before anything is reserved, so a 12-byte
// header "10000 10000" is a message, not 1.6 GB.
inline constexpr int kMaxN = 24, kMaxM = 48;

// Parses one problem line; on failure returns false and sets err.
inline bool parseLine(const std::string& line, DenseQp& q, std::string& err) {
  const char* p = line.c_str();
  auto readInt = [&](int& v, const char* what) {
    char* end = nullptr;
    errno = 0;
    const long x = std::strtol(p, &end, 10);
    if (end == p || errno != 0 || x < 0 || x > 10000 || (*end && *end != ' ' && *end != '\t' && *end != '\r')) {
      err = std::string("bad ") + what;
      return false;
    }
    v = int(x);
    p = end;
    return true;
  };
  if (!readInt(q.n, "n") || !readInt(q.m, "m")) return false;
  if (q.n < 1) { err = "n must be >= 1"; return false; }
  if (q.n > kMaxN || q.m > kMaxM) {
    err = "size n=" + std::to_string(q.n) + " m=" + std::to_string(q.m) + " not supported (n <= " +
          std::to_string(kMaxN) + ", m <= " + std::to_string(kMaxM) + ")";
    return false;
  }
  const size_t n = size_t(q.n), m = size_t(q.m);
  const size_t want = n * n + n + m * n + 2 * m;
  std::vector<double> v;
  v.reserve(want);
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
    if (!*p) break;
    char* end = nullptr;
    const double x = std::strtod(p, &end);
    // "inf" / "-inf" are bounds; NaN is no number.
    if (end == p || std::isnan(x) || (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n')) {
      size_t len = 0;
      while (p[len] && p[len] != ' ' && p[len] != '\t' && len < 20) ++len;
      err = "not a number: '" + std::string(p, len) + "' (field " + std::to_string(v.size() + 3) + ")";
      return false;
    }
    if (v.size() == want) break;  // one too many: reported below, without storing the rest
    v.push_back(x);
    p = end;
  }
  if (v.size() == want && *p) {
    err = "more than the " + std::to_string(want) + " numbers after 'n m' for n=" + std::to_string(n) +
          " m=" + std::to_string(m);
    return false;
  }
  if (v.size() != want) {
    err = "expected " + std::to_string(want) + " numbers after 'n m' for n=" + std::to_string(n) +
          " m=" + std::to_string(m) + ", got " + std::to_string(v.size());
    return false;
  }
  size_t k = 0;
  auto take = [&](std::vector<double>& dst, size_t cnt) {
    dst.assign(v.begin() + long(k), v.begin() + long(k + cnt));
    k += cnt;
  };
  take(q.H, n * n);
  take(q.g, n);
  take(q.A, m * n);
  take(q.lb, m);
  take(q.ub, m);
  return true;
}

// Copies a parsed problem into a fixed-size one of at least its size,
// padding with decoupled dummy variables (H = I, g = 0 -> x = 0) and free
// rows (0 in [-inf, inf]), which change neither the solution nor the objective.
template <typename Problem>
void toFixed(const DenseQp& q, Problem& p) {
  const double inf = INFINITY;
  p.H.setIdentity();
  p.g.setZero();
  p.A.setZero();
  p.lb.setConstant(-inf);
  p.ub.setConstant(inf);
  for (int i = 0; i < q.n; ++i)
    for (int j = 0; j < q.n; ++j) p.H(i, j) = q.H[size_t(i * q.n + j)];
  for (int i = 0; i < q.n; ++i) p.g(i) = q.g[size_t(i)];
  for (int i = 0; i < q.m; ++i) {
    for (int j = 0; j < q.n; ++j) p.A(i, j) = q.A[size_t(i * q.n + j)];
    p.lb(i) = q.lb[size_t(i)];
    p.ub(i) = q.ub[size_t(i)];
  }
}

}  // namespace qptext
