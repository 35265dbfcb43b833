#!/usr/bin/env bash
# The eight 0.15 m jumps in MuJoCo (omnileap-mujoco: the controller through
# the C interface, the MJCF generated from the config), judged by the same
# success criteria as on the built-in model (hil/closed_loop/jump_trial.hpp):
# every jump lands on its feet, |roll|, |pitch| < 15 deg after touchdown,
# no body contact, still 1 s after touchdown, not SAFE. The JSON is checked
# as well: one object per direction, in order, each a success, not clamped,
# landing within 20 % of the commanded distance.
set -u
bin=${OMNILEAP_BIN:-build/bin}
[ -x "$bin/omnileap-mujoco" ] || { echo "no $bin/omnileap-mujoco (libmujoco-dev missing?)"; exit 77; }
"$bin"/omnileap-mujoco --help | grep -q "^exit status: 0" || { echo "omnileap-mujoco --help lists no exit statuses"; exit 1; }
"$bin"/omnileap-mujoco --friction 5 2>/dev/null; [ $? -eq 2 ] || { echo "--friction 5: not a usage error (2)"; exit 1; }
"$bin"/omnileap-mujoco --jump 0 0.5 2>&1 | grep -q "beyond" || { echo "0.5 m forward: no reach error"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The generated MJCF loads back and names the config's foot sphere.
"$bin"/omnileap-mujoco --write-mjcf "$tmp/robot.xml" >/dev/null || { echo "--write-mjcf failed"; exit 1; }
grep -q '<geom name="FL_foot" type="sphere"' "$tmp/robot.xml" || { echo "no FL_foot sphere in the MJCF"; exit 1; }
"$bin"/omnileap-mujoco --sequence eight --json "$tmp/eight.json"
rc=$?
python3 - "$tmp/eight.json" <<'PY' || exit 1
import json, sys
runs = json.load(open(sys.argv[1]))
want = ["front", "back", "left", "right", "front-left", "front-right", "rear-left", "rear-right"]
bad = []
if [r["direction"] for r in runs] != want:
    bad.append("directions %s" % [r["direction"] for r in runs])
for r in runs:
    why = []
    if not r["success"]: why.append("not a success")
    if not r["touched_down"] or r["went_safe"] or r["timed_out"] or r["body_contact"]: why.append("flags")
    if max(abs(r["max_abs_roll_deg"]), abs(r["max_abs_pitch_deg"])) >= 15: why.append("tilt %.1f/%.1f deg" % (r["max_abs_roll_deg"], r["max_abs_pitch_deg"]))
    if r["end_speed"] >= 0.05 or r["end_rate"] >= 0.2: why.append("not still")
    if r["error_rel"] >= 0.20: why.append("landing error %.1f %%" % (100 * r["error_rel"]))
    if r["clamped"]: why.append("clamped")
    print("%-12s err %5.1f %%  pitch %5.1f deg  %s" % (r["direction"], 100 * r["error_rel"], r["max_abs_pitch_deg"], ", ".join(why) or "ok"))
    if why: bad.append(r["direction"] + ": " + ", ".join(why))
if bad:
    print("FAIL:", "; ".join(bad)); sys.exit(1)
PY
[ $rc -eq 0 ] || { echo "omnileap-mujoco exited $rc"; exit 1; }
echo "8 of 8 directions pass in MuJoCo"
