// Scale-aware KKT check for lb <= Ax <= ub QPs, written independently of the
// solver: stationarity, primal feasibility, the multiplier sign rule and
// complementarity, each relative to the magnitudes of the terms involved.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace qptest {

struct KktReport {
  double stationarity = 0;    // max_j |Hx+g+A'y|_j / scale of those terms
  double primal = 0;          // max_i bound violation / (|a_i||x| + |b_i|)
  double sign = 0;            // max wrong-signed |y_i| / multiplier scale
  double complementarity = 0; // max |y_i| * distance to its bound / (|y_i| (|a_i||x| + |b_i|))
  double worst() const { return std::max({stationarity, primal, sign, complementarity}); }
  std::string str() const {
    std::ostringstream o;
    o << "stat " << stationarity << " primal " << primal << " sign " << sign << " compl " << complementarity;
    return o.str();
  }
};

template <typename MH, typename VG, typename MA, typename VB, typename VX, typename VY>
KktReport kkt(const MH& H, const VG& g, const MA& A, const VB& lb, const VB& ub, const VX& x, const VY& y) {
  KktReport r;
  const long n = x.size(), m = y.size();
  // Stationarity, scaled by the largest term magnitude.
  double scale = 0;
  Eigen::VectorXd res(n);
  for (long j = 0; j < n; ++j) {
    double s = std::fabs(g(j)), v = g(j);
    for (long k = 0; k < n; ++k) { v += H(j, k) * x(k); s += std::fabs(H(j, k) * x(k)); }
    for (long i = 0; i < m; ++i) { v += A(i, j) * y(i); s += std::fabs(A(i, j) * y(i)); }
    res(j) = v;
    scale = std::max(scale, s);
  }
  if (scale == 0) scale = 1;
  r.stationarity = res.cwiseAbs().maxCoeff() / scale;
  double amax = A.size() ? A.cwiseAbs().maxCoeff() : 1.0;
  if (amax == 0) amax = 1;
  const double yscale = scale / amax;  // a multiplier this big matters in stationarity
  for (long i = 0; i < m; ++i) {
    double ax = 0, axs = 0;
    for (long j = 0; j < n; ++j) { ax += A(i, j) * x(j); axs += std::fabs(A(i, j) * x(j)); }
    const double lo = lb(i), hi = ub(i);
    const double bl = std::isfinite(lo) ? std::fabs(lo) : 0, bh = std::isfinite(hi) ? std::fabs(hi) : 0;
    const double rs = axs + std::max(bl, bh) + 1e-300;
    if (ax < lo) r.primal = std::max(r.primal, (lo - ax) / rs);
    if (ax > hi) r.primal = std::max(r.primal, (ax - hi) / rs);
    // y_i > 0 only at the upper bound, y_i < 0 only at the lower bound.
    if (y(i) > 0) {
      if (!std::isfinite(hi)) r.sign = std::max(r.sign, y(i) / yscale);
      else r.complementarity = std::max(r.complementarity, std::fabs(hi - ax) / rs);
    } else if (y(i) < 0) {
      if (!std::isfinite(lo)) r.sign = std::max(r.sign, -y(i) / yscale);
      else r.complementarity = std::max(r.complementarity, std::fabs(ax - lo) / rs);
    }
  }
  return r;
}

}  // namespace qptest
