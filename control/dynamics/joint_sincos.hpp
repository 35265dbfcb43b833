// sin and cos of the 12 joint angles, four at a time in SIMD lanes.
//
// The simulator (every physics step) and the whole-body controller (every
// CRBA/RNEA) need cos q and sin q of all 12 joints; libm's sincos is ~120
// instructions per angle, 12 of them were ~1/8 of a physics step. Here:
// Cody-Waite reduction by pi/2 (pi/2 split in three parts, the first two
// with short mantissas so n * part is exact for |n| < 2^29), then the
// classic minimax polynomials of sin and cos on [-pi/4, pi/4] (Cephes'
// coefficients), then the quadrant's swap and signs. Accurate to ~1 ulp
// (test: within 4e-16 of std::sin / std::cos). Angles beyond kMaxFastAngle
// or not finite take std::sin / std::cos, so the result is always the
// libm-quality one.
#pragma once

#include <cmath>

#include "interface/types.hpp"

namespace omnileap::dyn {

inline constexpr double kMaxFastAngle = 1e5;  // rad; beyond, the 3-part reduction loses bits

// s[i] = sin x[i], c[i] = cos x[i] for i < N (N a multiple of 4).
template <int N>
inline void sinCosLanes(const double* x, double* s, double* c) {
  static_assert(N % 4 == 0, "four lanes at a time");
  using A = Eigen::Array<double, 4, 1>;
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kP1 = 1.57079625129699707031;     // pi/2 = kP1 + kP2 + kP3
  constexpr double kP2 = 7.54978941586159635335e-8;
  constexpr double kP3 = 5.39030285815811905290e-15;
  for (int b = 0; b < N; b += 4) {
    const A xa(x[b], x[b + 1], x[b + 2], x[b + 3]);
    const A n = (xa * kTwoOverPi + 0.5).floor();  // nearest multiple of pi/2 (ties up)
    const A r = ((xa - n * kP1) - n * kP2) - n * kP3;
    const A z = r * r;
    const A ps = ((((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z + 2.75573136213857245213e-6) *
                       z -
                   1.98412698295895385996e-4) *
                      z +
                  8.33333333332211858878e-3) *
                     z -
                 1.66666666666666307295e-1));
    const A pc = ((((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z - 2.75573141792967388112e-7) *
                        z +
                    2.48015872888517045348e-5) *
                       z -
                   1.38888888888730564116e-3) *
                      z +
                  4.16666666666665929218e-2));
    const A sr = r + r * z * ps;
    const A cr = (1.0 - 0.5 * z) + z * z * pc;
    for (int l = 0; l < 4; ++l) {
      const int i = b + l;
      if (!(std::fabs(x[i]) <= kMaxFastAngle)) {  // also NaN and inf
        s[i] = std::sin(x[i]);
        c[i] = std::cos(x[i]);
        continue;
      }
      // Quadrant n mod 4: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s).
      const int q = static_cast<int>(static_cast<long long>(n[l]) & 3);
      const double sv = (q & 1) ? cr[l] : sr[l];
      const double cv = (q & 1) ? sr[l] : cr[l];
      s[i] = (q & 2) ? -sv : sv;
      c[i] = (q == 1 || q == 2) ? -cv : cv;
    }
  }
}

}  // namespace omnileap::dyn
