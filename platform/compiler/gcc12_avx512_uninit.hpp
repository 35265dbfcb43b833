// GCC 12's avx512fintrin.h reports "'__Y' is used uninitialized" inside its
// own intrinsics (_mm512_undefined_pd and friends, reached through Eigen's
// AVX-512 ptranspose) — a false positive in the system header, fixed in
// GCC 13. The Makefile force-includes this file (-include) for AVX-512
// robot targets only. It includes the intrinsics once with the warning off;
// the pragmas apply to the header's own lines, so -Wuninitialized stays an
// error everywhere in our code (tests/scripts/avx512_workaround.sh checks
// both).
#pragma once
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
