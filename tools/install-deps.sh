#!/usr/bin/env bash
# Checks the Debian packages omnileap's build, tests and plots need.
# As root it installs what is missing with apt-get; otherwise it prints the
# exact command to run and fails.
set -u
missing=()
need() { # need <package> <file that proves it is installed>
  [ -e "$2" ] || missing+=("$1")
}
need libeigen3-dev   /usr/include/eigen3/Eigen/Core
need libgtest-dev    /usr/include/gtest/gtest.h
need libgtest-dev    /usr/lib/x86_64-linux-gnu/libgtest.a
need libbenchmark-dev /usr/include/benchmark/benchmark.h
need gnuplot-nox     /usr/bin/gnuplot
need clang           /usr/bin/clang++
need libclang-rt-dev /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a
need valgrind        /usr/bin/valgrind
need python3         /usr/bin/python3
need can-utils       /usr/bin/candump
# Eigen must be 3.4 (fixed-size types with the runtime malloc guard we use).
if [ -e /usr/include/eigen3/Eigen/src/Core/util/Macros.h ]; then
  maj=$(awk '/define EIGEN_MAJOR_VERSION/{print $3}' /usr/include/eigen3/Eigen/src/Core/util/Macros.h)
  if [ "${maj:-0}" -lt 4 ]; then
    echo "omnileap: Eigen 3.${maj} found, 3.4 needed (Debian 12's libeigen3-dev)" >&2; exit 1
  fi
fi
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
pkgs=$(printf '%s\n' "${missing[@]}" | sort -u | tr '\n' ' ')
if [ "$(id -u)" -eq 0 ]; then
  echo "omnileap: installing missing Debian packages: $pkgs"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends $pkgs >/dev/null || {
    echo "omnileap: apt-get install failed for: $pkgs" >&2; exit 1; }
else
  echo "omnileap: missing Debian packages. Run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y $pkgs" >&2
  exit 1
fi
