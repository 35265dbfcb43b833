// Explicit instantiations of the N = 18 sizes (declared extern in
// dense_qp_sizes.hpp): the tests' 18x26 and qp-solve's 18x30 capacity. Their
// fully unrolled factorisation is the slowest compile under ASan + UBSan,
// hence a file of its own (see the Makefile, "SAN_FILE_FLAGS").
#include "control/qp/dense_qp_sizes.hpp"

namespace omnileap::qp {
template class DenseQpSolver<18, 26>;
template class DenseQpSolver<18, 30>;
}  // namespace omnileap::qp
