// Explicit instantiations of the sizes the project uses, so that the
// header-only solver is compiled once under the strict flags of control/
// (-Wconversion, -Wshadow, -fno-exceptions, ...) even before a client exists.
#include "control/qp/dense_qp.hpp"

namespace omnileap::qp {
template class DenseQpSolver<12, 20>;  // VMC ground-reaction forces
template class DenseQpSolver<18, 26>;
template class DenseQpSolver<3, 5>;
template class DenseQpSolver<4, 8>;
}  // namespace omnileap::qp
