#!/usr/bin/env bash
# make run: the eight-direction jump sequence on the built-in model, with
# the summary table, the JSON, the 1 kHz CSV log and the plots.
set -u
cd "$(dirname "$0")/.." || exit 2
mkdir -p build/sim
build/bin/omnileap-sim --sequence eight --json build/sim/eight.json --csv build/sim/eight.csv --plots build/sim
rc=$?
echo
echo "summary table above; per-jump JSON: build/sim/eight.json"
echo "1 kHz log: build/sim/eight.csv; plots: build/sim/torque_rr.png (rear-right torques, first jump), build/sim/com_path.png"
exit $rc
