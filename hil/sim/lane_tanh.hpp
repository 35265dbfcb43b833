// tanh of four numbers at a time (the joint friction's smoothed sign, 12
// joints per physics step: libm's tanh was ~1/10 of a physics step).
//
// tanh a = -t / (t + 2), t = expm1(-2 a), for a = |x| (sign restored), and
// expm1 by the usual reduction -2a = k ln2 + r, |r| <= ln2 / 2 (ln2 in two
// parts, the first with a short mantissa so k ln2_hi is exact), the Taylor
// series of expm1(r) to r^14 (its remainder is below 2e-17 relative), and
// expm1 = 2^k expm1(r) + (2^k - 1). Accurate to a few ulp (test: within
// 1e-15 relative of std::tanh). |x| is clamped to 19, where tanh already
// rounds to exactly 1; NaN and inf take std::tanh.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "interface/types.hpp"

namespace omnileap::hil {

inline Eigen::Array<double, 4, 1> tanhLanes(const Eigen::Array<double, 4, 1>& x) {
  using A = Eigen::Array<double, 4, 1>;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 = hi + lo
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kInvLn2 = 1.44269504088896338700e+00;
  const A a = x.abs().min(A::Constant(19.0));  // (NaN lanes are redone below)
  const A y = -2.0 * a;                         // in [-38, 0]
  const A k = (y * kInvLn2 - 0.5).ceil();       // nearest integer (ties toward 0), in [-55, 0]
  const A r = (y - k * kLn2Hi) - k * kLn2Lo;
  // expm1(r) = r (1 + r (1/2 + r (1/6 + ...))), 1/n! to n = 14.
  A p = A::Constant(1.0 / 87178291200.0);
  constexpr double kInvFact[13] = {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0,
                                   1.0 / 362880.0,     1.0 / 40320.0,     1.0 / 5040.0,       1.0 / 720.0,
                                   1.0 / 120.0,        1.0 / 24.0,        1.0 / 6.0,          1.0 / 2.0,
                                   1.0};
#pragma GCC unroll 13
  for (int i = 0; i < 13; ++i) p = p * r + kInvFact[i];
  const A em_r = p * r;
  A two_k;
  for (int l = 0; l < 4; ++l) {  // 2^k from its exponent bits
    const uint64_t bits = static_cast<uint64_t>(static_cast<int64_t>(k[l]) + 1023) << 52;
    double v;
    std::memcpy(&v, &bits, sizeof v);
    two_k[l] = v;
  }
  const A t = two_k * em_r + (two_k - 1.0);  // expm1(y), in (-1, 0]
  const A th = -t / (t + 2.0);      // tanh |x|; exactly 1 once |x| >= 19
  A out = th * x.sign();             // sign(0) = 0: tanh 0 = 0
  if (!std::isfinite(out.sum())) {   // a NaN or infinite x (sign() loses NaN)
    for (int l = 0; l < 4; ++l)
      if (!std::isfinite(x[l])) out[l] = std::tanh(x[l]);
  }
  return out;
}

}  // namespace omnileap::hil
