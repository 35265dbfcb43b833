#!/usr/bin/env bash
# omnileap-sim --sweep 8 --randomize: the JSON holds 8 jumps, each with its
# drawn plant (index 0..7, the seed, parameters inside their ranges), and
# --replay-draw K reruns draw K alone with the same parameters and the same
# result (every field of its JSON entry identical).
set -u
bin="${OMNILEAP_BIN:-build/bin}"
[ -x "$bin/omnileap-sim" ] || { echo "no $bin/omnileap-sim"; exit 77; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$bin/omnileap-sim" --help | grep -q -- "--replay-draw K" || { echo "--help does not list --replay-draw"; exit 1; }
"$bin/omnileap-sim" --jump 0 0.1 --randomize --no-plots --csv "$dir/x.csv" >/dev/null 2>&1
[ $? -eq 2 ] || { echo "--randomize without --sweep: not a usage error"; exit 1; }
"$bin/omnileap-sim" --sweep 8 --randomize --seed 3 --quiet --json "$dir/sweep.json" >"$dir/sweep.out" 2>&1
rc=$?
[ $rc -le 1 ] || { cat "$dir/sweep.out"; echo "sweep exit status $rc"; exit 1; }
grep -q "^sweep: .* of 8 succeeded" "$dir/sweep.out" || { cat "$dir/sweep.out"; echo "no sweep summary"; exit 1; }
grep -q "safe state" "$dir/sweep.out" || { echo "no safe-state count"; exit 1; }
k=5
"$bin/omnileap-sim" --replay-draw $k --seed 3 --no-plots --csv "$dir/replay.csv" --json "$dir/replay.json" \
  >"$dir/replay.out" 2>&1
rc=$?
[ $rc -le 1 ] || { cat "$dir/replay.out"; echo "replay exit status $rc"; exit 1; }
python3 - "$dir/sweep.json" "$dir/replay.json" $k <<'PY'
import json, sys
sweep = json.load(open(sys.argv[1]))
replay = json.load(open(sys.argv[2]))
k = int(sys.argv[3])
assert len(sweep) == 8, f"{len(sweep)} jumps in the sweep JSON"
for i, j in enumerate(sweep):
    d = j["draw"]
    assert d["index"] == i and d["seed"] == 3 and d["randomized"], d
    assert 0.4 <= d["mu"] <= 1.0 and 0.0 <= d["foot_radius"] <= 0.025, d
    assert 0.9 <= d["mass_scale"] <= 1.1 and all(abs(c) <= 0.01 for c in d["com_offset"]), d
    assert all(0.9 <= s <= 1.1 for s in d["kt_scale"]) and len(d["kt_scale"]) == 12, d
    assert all(0.5 <= s <= 2.0 for s in d["joint_friction_scale"]), d
    assert d["sensor_delay_ticks"] in (0, 1, 2) and d["command_delay_ticks"] in (0, 1, 2), d
    assert 0.1 <= d["distance_m"] and abs(j["distance_m"] - d["distance_m"]) < 1e-4, d
# draws differ from each other
assert len({j["draw"]["mu"] for j in sweep}) == 8
assert len(replay) == 1, f"{len(replay)} jumps in the replay JSON"
a, b = sweep[k], replay[0]
a.pop("direction"), b.pop("direction")  # the label only
if a != b:
    for key in a:
        if a[key] != b.get(key):
            print(f"draw {k}: {key}: sweep {a[key]} replay {b.get(key)}")
    sys.exit(1)
PY
