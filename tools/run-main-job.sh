#!/usr/bin/env bash
# make run: the eight-direction jump sequence on the built-in model, with
# the summary table, the JSON, the 1 kHz CSV log and the plots. Needs only
# build/bin/omnileap-sim (make run builds that one tool first; the other
# tools come with make tools or make).
set -u
cd "$(dirname "$0")/.." || exit 2
[ -x build/bin/omnileap-sim ] || { echo "build/bin/omnileap-sim not built: run make run (or make build/bin/omnileap-sim)" >&2; exit 2; }
mkdir -p build/sim
build/bin/omnileap-sim --sequence eight --json build/sim/eight.json --csv build/sim/eight.csv --plots build/sim
rc=$?
echo
echo "summary table above; per-jump JSON: build/sim/eight.json"
echo "1 kHz log: build/sim/eight.csv; plots: build/sim/torque_rr.png (rear-right torques, first jump),"
echo "  build/sim/com_path.png (CoM path of all eight jumps); the other tools: make tools"
exit $rc
