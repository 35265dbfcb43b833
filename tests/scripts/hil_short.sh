#!/usr/bin/env bash
# The short form of make hil in make test: one QEMU VM (tests/vm/hil.sh
# --short) runs the SocketCAN unit tests the host skips and a replay on vcan
# (omnileap-replay bus plays the stand golden into omnileap-replay robot),
# and prints the time it took. Skipped (77, one line: the reason) when the VM
# cannot be prepared: qemu, busybox or cpio missing, the RT kernel neither in
# build/downloads/ nor downloadable, or the static binaries not linked; in
# the sanitizer build at once (ASan cannot link static, so make SANITIZE=1
# test builds none). OMNILEAP_HIL_SHORT=0 skips it on purpose.
set -u
unset MAKEFLAGS MFLAGS MAKELEVEL
cd "$(dirname "$0")/../.." || exit 2
if [ "${OMNILEAP_HIL_SHORT:-1}" = 0 ]; then echo "skipped: OMNILEAP_HIL_SHORT=0"; exit 77; fi
case ${OMNILEAP_VARIANT:-} in *asan*) echo "skipped: under ASan (the VM runs static binaries, which ASan cannot link; make test runs it)"; exit 77 ;; esac
bash tests/vm/hil.sh --short --bin build/hil/bin
