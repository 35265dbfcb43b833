// The VMC ground-reaction-force QP instances of the QP unit tests: qp-gen's
// model and draws (tools/qp-gen/), so that the tests, the qp-solve tests and
// the benchmark files come from one generator.
#pragma once

#include <Eigen/Dense>

#include "tools/qp-gen/vmc_qp_draw.hpp"

namespace qptest {

using VmcQp = omnileap::qpgen::VmcQp;
using VmcRandom = omnileap::qpgen::PyRandom;
using VmcTrajectory = omnileap::qpgen::VmcTrajectory;

// An independent random instance (qp-gen --mode iid).
inline VmcQp makeVmcQp(VmcRandom& rng) { return omnileap::qpgen::buildVmcQp(omnileap::qpgen::drawIid(rng)); }

// A feasible point of every VMC instance (each foot: fx = fy = 0, fz = 5).
inline Eigen::VectorXd vmcFeasiblePoint() {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(12);
  for (int f = 0; f < 4; ++f) x0(3 * f + 2) = omnileap::qpgen::kFzMin;
  return x0;
}

}  // namespace qptest
