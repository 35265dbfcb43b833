#!/usr/bin/env bash
# The C interface drives one forward jump of the built-in model: the robot
# must land (one jump landed, standing, no body contact) and the body must
# have moved forward by at least half the commanded 0.15 m.
set -u
help=$("${OMNILEAP_BIN:-build/bin}"/capi-example --help) && echo "$help" | grep -q "^exit status: 0" \
  || { echo "capi-example --help lists no exit statuses"; exit 1; }
"${OMNILEAP_BIN:-build/bin}"/capi-example 0 2>/dev/null; [ $? -eq 2 ] || { echo "capi-example with one argument: not a usage error (2)"; exit 1; }
if [ -x "${OMNILEAP_BIN:-build/bin}"/omnileap-sim ]; then
  "${OMNILEAP_BIN:-build/bin}"/omnileap-sim --help | grep -q "^exit status: 0" || { echo "omnileap-sim --help lists no exit statuses"; exit 1; }
fi
out=$("${OMNILEAP_BIN:-build/bin}"/capi-example 0 0.15) || { echo "$out"; echo "capi-example failed"; exit 1; }
echo "$out"
x=$(echo "$out" | sed -n 's/.*body at (\([-0-9.]*\),.*/\1/p')
python3 -c "import sys; x=float('$x'); sys.exit(0 if x > 0.075 else 1)" || { echo "moved only $x m"; exit 1; }
echo "$out" | grep -q "PUSH" && echo "$out" | grep -q "FLIGHT" && echo "$out" | grep -q "LANDING"
