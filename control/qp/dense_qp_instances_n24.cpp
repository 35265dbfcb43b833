// Explicit instantiation of qp-solve's largest capacity, 24x48 (declared
// extern in dense_qp_sizes.hpp; N = 24 is the largest size the factorisation
// unrolls). A file of its own: under ASan + UBSan it is the slowest compile
// of the solver (see the Makefile, "SAN_FILE_FLAGS").
#include "control/qp/dense_qp_sizes.hpp"

namespace omnileap::qp {
template class DenseQpSolver<24, 48>;
}  // namespace omnileap::qp
