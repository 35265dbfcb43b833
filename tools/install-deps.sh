#!/usr/bin/env bash
# Checks the Debian packages omnileap's build, tests and plots need.
# As root it installs what is missing with apt-get; otherwise it prints the
# exact command to run and fails.
#
#   bash tools/install-deps.sh [--vm] [--timing] [--dry-run]
#
# --vm: the packages of the robot image and the QEMU scripts (make image,
#   make image-boot, make hil, tests/vm/fw_on_vcan.sh,
#   tests/unit/can_bus/run_in_vm.sh) instead: qemu-system-x86 (installed
#   with --no-install-recommends, as always), busybox-static, cpio,
#   can-utils (make hil copies candump and canplayer into the VM), xz-utils.
#   Not part of the build's step (make deps): they are large and only those
#   scripts need them; the scripts call this themselves.
# --timing: rt-tests (cyclictest), which tools/omnileap-fw-sim/timing_report.sh
#   runs beside the timing check once, for comparison with its own wake-up
#   latency figure; the script calls this itself.
# --dry-run: print what would be installed, install nothing (exit 1 if
#   anything is missing).
# Exit 0 = everything present (or installed), 1 = missing and not installed,
# 2 = usage.
set -u
vm=0
timing=0
dry=0
for a in "$@"; do
  case "$a" in
    --vm) vm=1 ;;
    --timing) timing=1 ;;
    --dry-run) dry=1 ;;
    --help|-h) sed -n 2,21p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install-deps.sh: unknown argument '$a' (try --help)" >&2; exit 2 ;;
  esac
done
missing=()
need() { # need <package> <file that proves it is installed>
  [ -e "$2" ] || missing+=("$1")
}
if [ $timing -eq 1 ]; then
  need rt-tests        /usr/bin/cyclictest
elif [ $vm -eq 1 ]; then
  need qemu-system-x86 /usr/bin/qemu-system-x86_64
  need busybox-static  /bin/busybox
  need cpio            /usr/bin/cpio
  need can-utils       /usr/bin/candump
  need xz-utils        /usr/bin/xz
else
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
need xz-utils        /usr/bin/xz
need libmujoco-dev   /usr/include/mujoco/mujoco.h
fi
# Eigen must be 3.4 (fixed-size types with the runtime malloc guard we use).
if [ -e /usr/include/eigen3/Eigen/src/Core/util/Macros.h ]; then
  maj=$(awk '/define EIGEN_MAJOR_VERSION/{print $3}' /usr/include/eigen3/Eigen/src/Core/util/Macros.h)
  if [ "${maj:-0}" -lt 4 ]; then
    echo "omnileap: Eigen 3.${maj} found, 3.4 needed (Debian 12's libeigen3-dev)" >&2; exit 1
  fi
fi
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
pkgs=$(printf '%s\n' "${missing[@]}" | sort -u | tr '\n' ' ')
if [ $dry -eq 1 ]; then
  echo "omnileap: missing Debian packages (--dry-run, not installed): $pkgs"
  exit 1
elif [ "$(id -u)" -eq 0 ]; then
  echo "omnileap: installing missing Debian packages: $pkgs"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends $pkgs >/dev/null || {
    echo "omnileap: apt-get install failed for: $pkgs" >&2; exit 1; }
else
  echo "omnileap: missing Debian packages. Run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y $pkgs" >&2
  exit 1
fi
