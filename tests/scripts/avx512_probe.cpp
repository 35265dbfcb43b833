// A translation unit that reaches Eigen's AVX-512 kernels (a dynamic-size
// product with a transpose). Under GCC 12 at an AVX-512 target it trips the
// -Wuninitialized false positive inside avx512fintrin.h; see
// tests/scripts/avx512_workaround.sh.
#include <Eigen/Dense>

Eigen::MatrixXd productWithTranspose(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a * b.transpose();
}
