// Explicit instantiations of the sizes up to N = 12 that the project uses
// (declared extern in dense_qp_sizes.hpp), so that the header-only solver is
// compiled once under the strict flags of control/ (-Wconversion, -Wshadow,
// -fno-exceptions, ...) even before a client exists, and so that tools and
// tests link these instead of compiling them again. The larger sizes are in
// dense_qp_instances_n18.cpp and dense_qp_instances_n24.cpp: one file each,
// compiled in parallel and with sanitizer flags of their own (Makefile).
#include "control/qp/dense_qp_sizes.hpp"

namespace omnileap::qp {
template class DenseQpSolver<3, 5>;
template class DenseQpSolver<4, 8>;
template class DenseQpSolver<12, 20>;  // VMC ground-reaction forces
template class DenseQpSolver<12, 32>;  // landing WBC with torque rows
}  // namespace omnileap::qp
