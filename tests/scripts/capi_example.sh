#!/usr/bin/env bash
# The C interface drives one forward jump of the built-in model: the robot
# must land (one jump landed, standing, no body contact) and the body must
# have moved forward by at least half the commanded 0.15 m.
set -u
out=$("${OMNILEAP_BIN:-build/bin}"/capi-example 0 0.15) || { echo "$out"; echo "capi-example failed"; exit 1; }
echo "$out"
x=$(echo "$out" | sed -n 's/.*body at (\([-0-9.]*\),.*/\1/p')
python3 -c "import sys; x=float('$x'); sys.exit(0 if x > 0.075 else 1)" || { echo "moved only $x m"; exit 1; }
echo "$out" | grep -q "PUSH" && echo "$out" | grep -q "FLIGHT" && echo "$out" | grep -q "LANDING"
