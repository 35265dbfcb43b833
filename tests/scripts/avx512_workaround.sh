#!/usr/bin/env bash
# The GCC 12 AVX-512 header workaround (platform/compiler/gcc12_avx512_uninit.hpp),
# which the Makefile adds to AVX-512 robot targets only, does what it says:
#  - without it, an Eigen product at -march=x86-64-v4 fails -Werror with the
#    false positive from avx512fintrin.h (if this compiler no longer has the
#    bug, the workaround is not needed and the test says so);
#  - with it, the same file compiles with every warning still an error;
#  - it silences nothing in our own code: a real use of an uninitialised
#    variable in the same file still fails.
set -u
cd "$(dirname "$0")/../.." || exit 2
cxx=${CXX:-g++}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
flags=(-std=c++17 -isystem /usr/include/eigen3 -Wall -Wextra -Werror -O1 -march=x86-64-v4 -c)
fix=(-include platform/compiler/gcc12_avx512_uninit.hpp)
if $cxx "${flags[@]}" tests/scripts/avx512_probe.cpp -o "$tmp/a.o" 2>"$tmp/without.txt"; then
  echo "note: $($cxx --version | head -1) compiles the probe without the workaround (bug fixed)"
else
  grep -q "avx512fintrin.h" "$tmp/without.txt" ||
    { echo "FAIL: the probe fails without the workaround, but not in avx512fintrin.h:"; head -5 "$tmp/without.txt"; exit 1; }
  echo "ok: without the workaround: $(grep -c 'error:' "$tmp/without.txt") errors from avx512fintrin.h"
fi
$cxx "${flags[@]}" "${fix[@]}" tests/scripts/avx512_probe.cpp -o "$tmp/b.o" 2>"$tmp/with.txt" ||
  { echo "FAIL: the probe does not compile with the workaround:"; head -5 "$tmp/with.txt"; exit 1; }
echo "ok: with the workaround: compiles with -Werror"
{ cat tests/scripts/avx512_probe.cpp; echo 'int ownBug() { int x; return x + 1; }'; } > "$tmp/own.cpp"
if $cxx "${flags[@]}" "${fix[@]}" -I. "$tmp/own.cpp" -o "$tmp/c.o" 2>"$tmp/own.txt"; then
  echo "FAIL: the workaround also hid an uninitialised variable in our own code"; exit 1
fi
grep -q "own.cpp.*uninitialized" "$tmp/own.txt" || { echo "FAIL: unexpected error:"; head -5 "$tmp/own.txt"; exit 1; }
echo "ok: an uninitialised variable in our own code is still an error"
