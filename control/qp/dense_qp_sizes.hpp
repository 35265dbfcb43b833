// The solver sizes compiled once, in control/qp (dense_qp_instances*.cpp),
// declared `extern template`: a file that includes this header instead of
// dense_qp.hpp links those instances and does not compile the solver for
// them again. The fully unrolled factorisation (N <= 24) makes every size an
// expensive compile (under ASan + UBSan about 50 s for 12x20, minutes for
// 24x48), so tools and tests that use several sizes include this header.
// The firmware's controllers (control/vmc, control/wbc) include dense_qp.hpp
// itself: their solve is instantiated, and inlined, in their own file.
#pragma once

#include "control/qp/dense_qp.hpp"

namespace omnileap::qp {
extern template class DenseQpSolver<3, 5>;
extern template class DenseQpSolver<4, 8>;
extern template class DenseQpSolver<12, 20>;  // VMC ground-reaction forces
extern template class DenseQpSolver<12, 32>;  // landing WBC with torque rows
extern template class DenseQpSolver<18, 26>;
extern template class DenseQpSolver<18, 30>;
extern template class DenseQpSolver<24, 48>;  // qp-solve's largest capacity
}  // namespace omnileap::qp
