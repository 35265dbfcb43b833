#!/usr/bin/env bash
# The same jumps on both engines, side by side: omnileap-sim (the built-in
# model) and omnileap-mujoco, one markdown table row per jump (landing error
# / commanded distance, max |pitch| after touchdown, success).
#
#   bash tools/omnileap-mujoco/compare_engines.sh [BIN_DIR] [-- ARGS...]
#
# ARGS are the jump plan and options both tools take (default:
# --sequence eight); e.g. -- --sequence eight --friction 0.8, or
# -- --sequence consecutive --count 5. MUJOCO_ARGS adds options for
# omnileap-mujoco alone (e.g. MUJOCO_ARGS="--foot-radius 0.02").
set -u
bin=build/bin
if [ $# -gt 0 ] && [ "$1" != "--" ]; then bin=$1; shift; fi
[ "${1:-}" = "--" ] && shift
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(--sequence eight)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin"/omnileap-sim "${args[@]}" --quiet --no-plots --csv "$tmp/sim.csv" --json "$tmp/sim.json" >/dev/null
# shellcheck disable=SC2086
"$bin"/omnileap-mujoco "${args[@]}" ${MUJOCO_ARGS:-} --quiet --json "$tmp/mj.json" >/dev/null
python3 - "$tmp/sim.json" "$tmp/mj.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
print("| jump | built-in: error | pitch | result | MuJoCo: error | pitch | result |")
print("|---|---|---|---|---|---|---|")
for x, y in zip(a, b):
    f = lambda r: "%.1f %% | %.1f° | %s" % (100 * r["error_rel"], r["max_abs_pitch_deg"], "ok" if r["success"] else "**fail**")
    print("| %s %.2f m | %s | %s |" % (x["direction"], x["distance_m"], f(x), f(y)))
ok = lambda rs: sum(r["success"] for r in rs)
print("| success | %d/%d | | | %d/%d | | |" % (ok(a), len(a), ok(b), len(b)))
PY
