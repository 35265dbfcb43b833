#!/usr/bin/env bash
# The robot binary ships without the simulator: no symbol of the hil/ code
# (the built-in model, the actuator/IMU emulators, the in-process buses) is
# in omnileap-fw. Checked two ways on the check build ($OMNILEAP_BIN, with
# debug info): by namespace (every hil/ source is in omnileap::hil) and by
# source file (nm -l: any defined symbol whose line info points into hil/,
# which also catches anonymous-namespace and inline code). The host tool
# omnileap-fw-sim links hil/ and must show both, so the check is known to see it.
set -u
# Run make as a fresh top-level build, not as part of the make that runs the tests.
unset MAKEFLAGS MFLAGS MAKELEVEL
BIN_DIR=${OMNILEAP_BIN:-build/bin}
fw=$BIN_DIR/omnileap-fw
sim=$BIN_DIR/omnileap-fw-sim
[ -x "$fw" ] || { echo "robot_binary_no_hil: $fw not built"; exit 1; }
command -v nm >/dev/null || { echo "nm not found"; exit 77; }

# hil_symbols <binary>: the offending lines, one per symbol.
hil_symbols() {
  {
    nm -C --defined-only "$1" | grep -E 'omnileap::hil::'
    nm -l --defined-only "$1" | grep -E '[[:space:]](\S*/)?hil/[a-z_]+/[^ /]+:[0-9]+$'
  } | sort -u
}

hits=$(hil_symbols "$fw")
if [ -n "$hits" ]; then
  echo "FAIL: $fw contains $(wc -l <<<"$hits") symbols from hil/:"
  head -20 <<<"$hits" | sed 's/^/    /'
  exit 1
fi
# Linked modules, from the build's own closure of firmware/main/DEPS: none
# from hil/ (the Makefile also refuses to build such a robot binary).
mods=$(make --no-print-directory -s print-ROBOT_MODULES 2>&1)
case "$mods" in
  "ROBOT_MODULES = "*) ;;
  *) echo "FAIL: the build did not list the robot binary's modules: $mods"; exit 1 ;;
esac
if grep -qE '(^| )hil/' <<<"$mods"; then echo "FAIL: the robot binary links a hil/ module: $mods"; exit 1; fi
# The same check on a binary that does link the model must find it.
if [ -x "$sim" ]; then
  n=$(hil_symbols "$sim" | wc -l)
  [ "$n" -gt 0 ] || { echo "FAIL: no hil/ symbol found even in $sim: the check is blind"; exit 1; }
  echo "robot_binary_no_hil: ok ($fw: none; $sim: $n hil/ symbols, as expected)"
else
  echo "robot_binary_no_hil: ok ($fw: no hil/ symbol)"
fi
