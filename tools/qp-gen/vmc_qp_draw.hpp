// How qp-gen (and the QP unit tests) draw the parameters of VMC instances:
//   iid   every foot coordinate nominal + U(-3 cm, 3 cm), a_ref x, y in
//         U(-20, 20) and z in U(10, 40) m/s^2, wdot_ref in U(-20, 20) rad/s^2,
//         drawn in that order (feet FR..RL, x y z each; a; wdot)
//   traj  a smooth 1 kHz trajectory: each of those 18 parameters is
//         mid + half sin(2 pi f t + phi) with mid, half spanning the same
//         range, f in U(0.5, 3) Hz, phi in U(0, 2 pi), t = k ms for instance k;
//         consecutive instances are close, as consecutive control ticks are
#pragma once

#include <cmath>

#include "tools/qp-gen/py_random.hpp"
#include "tools/qp-gen/vmc_qp_model.hpp"

namespace omnileap::qpgen {

inline VmcParams drawIid(PyRandom& rng) {
  VmcParams v;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) v.foot[i][j] = kNominalFoot[i][j] + rng.uniform(-kFootPerturb, kFootPerturb);
  v.a_ref[0] = rng.uniform(kAxyRange[0], kAxyRange[1]);
  v.a_ref[1] = rng.uniform(kAxyRange[0], kAxyRange[1]);
  v.a_ref[2] = rng.uniform(kAzRange[0], kAzRange[1]);
  for (int j = 0; j < 3; ++j) v.wdot_ref[j] = rng.uniform(kWdotRange[0], kWdotRange[1]);
  return v;
}

class VmcTrajectory {
 public:
  // Draws the 18 oscillators (frequency, then phase, for each parameter in
  // drawIid's order); the trajectory itself uses no more random numbers.
  explicit VmcTrajectory(PyRandom& rng) {
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) osc_[k++] = make(rng, kNominalFoot[i][j] - kFootPerturb, kNominalFoot[i][j] + kFootPerturb);
    osc_[k++] = make(rng, kAxyRange[0], kAxyRange[1]);
    osc_[k++] = make(rng, kAxyRange[0], kAxyRange[1]);
    osc_[k++] = make(rng, kAzRange[0], kAzRange[1]);
    for (int j = 0; j < 3; ++j) osc_[k++] = make(rng, kWdotRange[0], kWdotRange[1]);
  }
  // The parameters of instance `tick` (t = tick ms).
  VmcParams at(long tick) const {
    const double t = double(tick) * 1e-3;
    VmcParams v;
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) v.foot[i][j] = eval(osc_[k++], t);
    for (int j = 0; j < 3; ++j) v.a_ref[j] = eval(osc_[k++], t);
    for (int j = 0; j < 3; ++j) v.wdot_ref[j] = eval(osc_[k++], t);
    return v;
  }

 private:
  struct Osc {
    double mid, half, freq, phase;
  };
  static constexpr double kPi = 3.141592653589793;
  static Osc make(PyRandom& rng, double lo, double hi) {
    Osc o;
    o.mid = (lo + hi) / 2.0;
    o.half = (hi - lo) / 2.0;
    o.freq = rng.uniform(0.5, 3.0);
    o.phase = rng.uniform(0.0, 2.0 * kPi);
    return o;
  }
  static double eval(const Osc& o, double t) { return o.mid + o.half * std::sin(2.0 * kPi * o.freq * t + o.phase); }
  Osc osc_[18];
};

}  // namespace omnileap::qpgen
