// Spatial (6D) algebra in Featherstone's convention, fixed-size and inline.
//
// Motion vectors m = [angular w; linear v] (v: velocity of the frame origin),
// force vectors f = [moment n about the frame origin; force f]. A Plücker
// transform child <- parent is stored as (E, r): E rotates parent coordinates
// into child coordinates, r is the child origin in parent coordinates, so
//     X = [E 0; -E skew(r)  E]   (motion),   X^* = X^{-T} (force).
// Only the few operations the tree algorithms need, written out on 3-vectors
// so nothing ever builds a 6x6 transform in the hot loops.
#pragma once

#include "interface/types.hpp"

namespace omnileap::spatial {

inline Vec3 ang(const Vec6& m) { return m.head<3>(); }
inline Vec3 lin(const Vec6& m) { return m.tail<3>(); }
// Element-wise on purpose: Eigen's comma initializer with vector operands
// assigns through dynamic-size blocks, ~10x slower here.
inline Vec6 make6(const Vec3& a, const Vec3& l) {
  Vec6 r;
  r[0] = a[0], r[1] = a[1], r[2] = a[2];
  r[3] = l[0], r[4] = l[1], r[5] = l[2];
  return r;
}

// Motion cross product v x m.
inline Vec6 crossMotion(const Vec6& v, const Vec6& m) {
  const Vec3 w = v.head<3>(), vo = v.tail<3>();
  const Vec3 mw = m.head<3>(), mv = m.tail<3>();
  return make6(w.cross(mw), w.cross(mv) + vo.cross(mw));
}

// Force cross product v x* f.
inline Vec6 crossForce(const Vec6& v, const Vec6& f) {
  const Vec3 w = v.head<3>(), vo = v.tail<3>();
  const Vec3 n = f.head<3>(), ff = f.tail<3>();
  return make6(w.cross(n) + vo.cross(ff), w.cross(ff));
}

// Coordinate rotation E (parent -> child) of a frame turned by angle q about
// the unit axis a of the parent: E = Rot(a, q)^T.
inline Mat3 rotationAboutAxisTransposed(const Vec3& a, double q) {
  return Eigen::AngleAxisd(q, a).toRotationMatrix().transpose();
}

struct Transform {
  Mat3 E = Mat3::Identity();  // parent -> child coordinates
  Vec3 r = Vec3::Zero();      // child origin in parent coordinates

  // Motion parent -> child: [E w; E (v - r x w)].
  Vec6 applyMotion(const Vec6& m) const {
    const Vec3 w = m.head<3>();
    return make6(E * w, E * (m.tail<3>() - r.cross(w)));
  }
  // Motion child -> parent (X^{-1} m): [E^T w; E^T v + r x (E^T w)].
  Vec6 invApplyMotion(const Vec6& m) const {
    const Vec3 w = E.transpose() * m.head<3>();
    return make6(w, E.transpose() * m.tail<3>() + r.cross(w));
  }
  // Force child -> parent (X^T f): [E^T n + r x (E^T f); E^T f].
  Vec6 transposeApplyForce(const Vec6& f) const {
    const Vec3 ff = E.transpose() * f.tail<3>();
    return make6(E.transpose() * f.head<3>() + r.cross(ff), ff);
  }
  // Force parent -> child (X^* f): [E (n - r x f); E f].
  Vec6 applyForce(const Vec6& f) const {
    const Vec3 ff = f.tail<3>();
    return make6(E * (f.head<3>() - r.cross(ff)), E * ff);
  }
  // The 6x6 motion transform (tests and the articulated-inertia update).
  Mat6 matrix() const {
    Mat6 X;
    X.topLeftCorner<3, 3>() = E;
    X.topRightCorner<3, 3>().setZero();
    X.bottomLeftCorner<3, 3>() = -E * skew(r);
    X.bottomRightCorner<3, 3>() = E;
    return X;
  }
};

// Composition: (a * b) maps grandparent -> child when b maps grandparent ->
// parent and a maps parent -> child.
inline Transform compose(const Transform& a, const Transform& b) {
  Transform c;
  c.E = a.E * b.E;
  c.r = b.r + b.E.transpose() * a.r;
  return c;
}

// Rigid-body inertia about a frame origin, in that frame: mass m, first
// moment h = m c, rotational inertia Ibar about the origin.
//     I = [Ibar  skew(h); skew(h)^T  m 1]
struct RigidInertia {
  double m = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 Ibar = Mat3::Zero();

  static RigidInertia fromCom(double mass, const Vec3& com, const Mat3& I_com) {
    RigidInertia I;
    I.m = mass;
    I.h = mass * com;
    const Mat3 C = skew(com);
    I.Ibar = I_com - mass * C * C;  // parallel axis: I_com + m (|c|^2 1 - c c^T)
    return I;
  }
  RigidInertia& operator+=(const RigidInertia& o) {
    m += o.m;
    h += o.h;
    Ibar += o.Ibar;
    return *this;
  }
  // Momentum I v.
  Vec6 operator*(const Vec6& v) const {
    const Vec3 w = v.head<3>(), vo = v.tail<3>();
    return make6(Ibar * w + h.cross(vo), m * vo - h.cross(w));
  }
  Vec3 com() const { return h / m; }
  Mat6 matrix() const {
    Mat6 I;
    const Mat3 H = skew(h);
    I.topLeftCorner<3, 3>() = Ibar;
    I.topRightCorner<3, 3>() = H;
    I.bottomLeftCorner<3, 3>() = H.transpose();
    I.bottomRightCorner<3, 3>() = m * Mat3::Identity();
    return I;
  }
};

// X^T I X for a general symmetric 6x6 inertia I = [A B; B^T D] given in the
// child frame: the same inertia in the parent frame. With X = diag(E, E) T,
// T = [1 0; -S 1], S = skew(r), and primes for blocks rotated into parent
// axes (A' = E^T A E, ...):
//     X^T I X = [A' - B'S + S B'^T - S D' S,  B' + S D';  (B' + S D')^T,  D'].
// Written blockwise so it costs a few 3x3 products instead of two 6x6 ones.
inline Mat6 transformInertiaToParent(const Transform& X, const Mat6& I) {
  const Mat3 Et = X.E.transpose();
  const Mat3 A = Et * I.topLeftCorner<3, 3>() * X.E;
  const Mat3 B = Et * I.topRightCorner<3, 3>() * X.E;
  const Mat3 D = Et * I.bottomRightCorner<3, 3>() * X.E;
  const Mat3 S = skew(X.r);
  const Mat3 Bs = B + S * D;
  const Mat3 BS = B * S;
  Mat6 out;
  out.topLeftCorner<3, 3>() = A - BS - BS.transpose() - S * D * S;  // S B^T = -(B S)^T
  out.topRightCorner<3, 3>() = Bs;
  out.bottomLeftCorner<3, 3>() = Bs.transpose();
  out.bottomRightCorner<3, 3>() = D;
  return out;
}

// The same as transformInertiaToParent when X.E is a rotation about the
// coordinate axis `axis` (a revolute joint of this robot): the rotation
// only mixes two coordinates, so it is applied as Givens-like row/column
// updates, then the origin shift uses three 3x3 products. About 3x cheaper;
// the articulated-body algorithm spends most of its time here.
inline Mat6 transformInertiaToParentAboutAxis(const Transform& X, int axis, const Mat6& I) {
  const int j = (axis + 1) % 3, k = (axis + 2) % 3;
  // E^T = Rot(axis, th): E^T(j, j) = c, E^T(j, k) = -s, E^T(k, j) = s.
  const double c = X.E(j, j), s = X.E(j, k);
  Mat6 M = I;
  for (int off = 0; off < 6; off += 3) {  // rows: M <- diag(E^T, E^T) M
    const int rj = j + off, rk = k + off;
    for (int col = 0; col < 6; ++col) {
      const double a = M(rj, col), b = M(rk, col);
      M(rj, col) = c * a - s * b;
      M(rk, col) = s * a + c * b;
    }
  }
  for (int off = 0; off < 6; off += 3) {  // columns: M <- M diag(E, E)
    const int cj = j + off, ck = k + off;
    for (int row = 0; row < 6; ++row) {
      const double a = M(row, cj), b = M(row, ck);
      M(row, cj) = c * a - s * b;
      M(row, ck) = s * a + c * b;
    }
  }
  const Mat3 S = skew(X.r);
  const Mat3 A = M.topLeftCorner<3, 3>(), B = M.topRightCorner<3, 3>(), D = M.bottomRightCorner<3, 3>();
  const Mat3 SD = S * D;
  const Mat3 BS = B * S;
  const Mat3 Bs = B + SD;
  Mat6 out;
  out.topLeftCorner<3, 3>() = A - BS - BS.transpose() - SD * S;
  out.topRightCorner<3, 3>() = Bs;
  out.bottomLeftCorner<3, 3>() = Bs.transpose();
  out.bottomRightCorner<3, 3>() = D;
  return out;
}

}  // namespace omnileap::spatial
