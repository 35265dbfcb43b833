// A joint rotation about a coordinate axis AX of the link frame, applied
// without a 3x3 product: E = Rot(AX, th)^T (parent -> child coordinates)
// only mixes the two coordinates J, K other than the axis,
//   child_J = c parent_J - s parent_K,   child_K = s parent_J + c parent_K,
// with c = cos th, s = sin th. Written once for any number type: a double
// (one link at a time: hil/model's link-by-link ABA) or a 4-wide lane array
// (the four legs at once: leg_lanes.hpp, the lane ABA/CRBA/RNEA).
//   E: has .c and .s;  V: a 3-vector with operator[];
//   M: a 3x3 array (M[row][col]);  S: a symmetric 3x3 with at(i, j) (6 numbers).
#pragma once

#include <type_traits>

namespace omnileap::dyn {

namespace axis_detail {
// The vector type a rotation returns: V itself, or the plain Eigen vector
// when V is an Eigen expression (x - y passed straight in).
template <class V, class = void>
struct Plain {
  using type = V;
};
template <class V>
struct Plain<V, std::void_t<typename V::PlainObject>> {
  using type = typename V::PlainObject;
};
}  // namespace axis_detail

template <int AX>
struct CoordinateAxisRotation {
  static_assert(AX >= 0 && AX < 3, "a coordinate axis");
  static constexpr int J = (AX + 1) % 3, K = (AX + 2) % 3;

  // E x.
  template <class E, class V>
  static typename axis_detail::Plain<V>::type toChild(const E& e, const V& x) {
    typename axis_detail::Plain<V>::type y;
    y[AX] = x[AX];
    y[J] = e.c * x[J] - e.s * x[K];
    y[K] = e.s * x[J] + e.c * x[K];
    return y;
  }
  // E^T x.
  template <class E, class V>
  static typename axis_detail::Plain<V>::type toParent(const E& e, const V& x) {
    typename axis_detail::Plain<V>::type y;
    y[AX] = x[AX];
    y[J] = e.c * x[J] + e.s * x[K];
    y[K] = -e.s * x[J] + e.c * x[K];
    return y;
  }
  // O = E^T M E for a general 3x3 block: rows, then columns, mixed alike.
  template <class E, class M>
  static void congruenceGeneral(const E& e, const M& m, M& o) {
    using T = std::decay_t<decltype(m[0][0])>;
    for (int col = 0; col < 3; ++col) {
      o[AX][col] = m[AX][col];
      o[J][col] = e.c * m[J][col] + e.s * m[K][col];
      o[K][col] = -e.s * m[J][col] + e.c * m[K][col];
    }
    for (int row = 0; row < 3; ++row) {
      const T a = o[row][J], b = o[row][K];
      o[row][J] = e.c * a + e.s * b;
      o[row][K] = -e.s * a + e.c * b;
    }
  }
  // The same for a symmetric block: 6 numbers in, 6 out (o is not m).
  template <class E, class S>
  static void congruenceSymmetric(const E& e, const S& m, S& o) {
    using T = std::decay_t<decltype(e.c)>;
    const T cc = e.c * e.c, ss = e.s * e.s, cs = e.c * e.s;
    // References where at() returns one (lanes: no copies); o must not be m.
    const auto &mjj = m.at(J, J), &mkk = m.at(K, K), &mjk = m.at(J, K);
    const auto &maj = m.at(AX, J), &mak = m.at(AX, K);
    o.at(AX, AX) = m.at(AX, AX);
    o.at(AX, J) = e.c * maj + e.s * mak;
    o.at(AX, K) = -e.s * maj + e.c * mak;
    o.at(J, J) = cc * mjj + 2.0 * cs * mjk + ss * mkk;
    o.at(K, K) = ss * mjj - 2.0 * cs * mjk + cc * mkk;
    o.at(J, K) = cs * (mkk - mjj) + (cc - ss) * mjk;
  }
};

}  // namespace omnileap::dyn
