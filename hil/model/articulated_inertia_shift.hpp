// parent += X^T I X: an articulated inertia I = [A B; B^T D] (A, D
// symmetric, 6 numbers each; B 3x3) of a link whose joint turns about the
// coordinate axis AX, moved into its parent's frame and added there.
// X = [E 0; -E S  E] with S = skew(r), r the joint's position in the parent.
// With primes for blocks rotated into parent axes (A' = E^T A E, ...) and
// G = S D':
//   D_p = D',  B_p = B' + G,  A_p = A' - P - P^T,  P = (B' + G / 2) S,
// because -B'S + S B'^T - S D' S = -(K S + (K S)^T) for K = B' + G / 2
// (S D' S is symmetric and S^T = -S). No 6x6 product.
//
// One definition for any number type: the link-by-link ABA (doubles,
// articulated_body.cpp) and the lane ABA (four legs in 4-wide arrays,
// articulated_body_legs.cpp). Art: members A, D (symmetric, .d[6] and
// .at(i, j)) and B (T[3][3]); E: .c, .s; R: a 3-vector with operator[].
#pragma once

#include <type_traits>

#include "control/dynamics/coordinate_axis_rotation.hpp"

namespace omnileap::hil {

// I -= U D^-1 U^T for a revolute joint about AX (U = sg [Ua; Ub], sg^2 = 1;
// W = D^-1 [Ua; Ub]): the articulated inertia the parent sees through the
// joint. Symmetric rank-1 downdates of A and D (6 entries each), B in full.
// Forced inline: as a call, -O2 reloads U and W after every store to I
// (model_step +1.3 % instructions).
template <class Art, class V>
__attribute__((always_inline)) inline void downdateThroughJoint(const V& Ua, const V& Ub, const V& Wa,
                                                                const V& Wb, Art& I) {
  I.A.d[0] -= Wa[0] * Ua[0], I.A.d[1] -= Wa[1] * Ua[1], I.A.d[2] -= Wa[2] * Ua[2];
  I.A.d[3] -= Wa[0] * Ua[1], I.A.d[4] -= Wa[0] * Ua[2], I.A.d[5] -= Wa[1] * Ua[2];
  I.D.d[0] -= Wb[0] * Ub[0], I.D.d[1] -= Wb[1] * Ub[1], I.D.d[2] -= Wb[2] * Ub[2];
  I.D.d[3] -= Wb[0] * Ub[1], I.D.d[4] -= Wb[0] * Ub[2], I.D.d[5] -= Wb[1] * Ub[2];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) I.B[i][k] -= Wa[i] * Ub[k];
}

template <int AX, class E, class R, class Art>
void addArticulatedToParent(const E& e, const R& r, const Art& I, Art& parent) {
  using Rot = dyn::CoordinateAxisRotation<AX>;
  using Sym = std::decay_t<decltype(I.A)>;
  using Block = std::remove_cv_t<std::remove_reference_t<decltype(I.B)>>;
  using T = std::decay_t<decltype(I.B[0][0])>;
  Sym Ar, Dr;
  Block Br;
  Rot::congruenceSymmetric(e, I.A, Ar);
  Rot::congruenceGeneral(e, I.B, Br);
  Rot::congruenceSymmetric(e, I.D, Dr);
  const auto &rx = r[0], &ry = r[1], &rz = r[2];
  Block K;
  for (int l = 0; l < 3; ++l) {
    // Column l of D' (symmetric: = row l), read once.
    const auto &d0 = Dr.at(0, l), &d1 = Dr.at(1, l), &d2 = Dr.at(2, l);
    const T g0 = -rz * d1 + ry * d2;  // G = S D', column l
    const T g1 = rz * d0 - rx * d2;
    const T g2 = -ry * d0 + rx * d1;
    parent.B[0][l] += Br[0][l] + g0;
    parent.B[1][l] += Br[1][l] + g1;
    parent.B[2][l] += Br[2][l] + g2;
    K[0][l] = Br[0][l] + 0.5 * g0;
    K[1][l] = Br[1][l] + 0.5 * g1;
    K[2][l] = Br[2][l] + 0.5 * g2;
  }
  Block P;  // K S
  for (int i = 0; i < 3; ++i) {
    P[i][0] = K[i][1] * rz - K[i][2] * ry;
    P[i][1] = K[i][2] * rx - K[i][0] * rz;
    P[i][2] = K[i][0] * ry - K[i][1] * rx;
  }
  parent.A.d[0] += Ar.d[0] - 2.0 * P[0][0];
  parent.A.d[1] += Ar.d[1] - 2.0 * P[1][1];
  parent.A.d[2] += Ar.d[2] - 2.0 * P[2][2];
  parent.A.d[3] += Ar.d[3] - P[0][1] - P[1][0];
  parent.A.d[4] += Ar.d[4] - P[0][2] - P[2][0];
  parent.A.d[5] += Ar.d[5] - P[1][2] - P[2][1];
  for (int i = 0; i < 6; ++i) parent.D.d[i] += Dr.d[i];
}

}  // namespace omnileap::hil
