#!/usr/bin/env bash
# make bench: runs every benchmark binary, then callgrind instruction counts,
# and merges the results into build/bench/{control,drivers,sim}.json.
# The control loop's benchmarks are pinned to CPU 1 (taskset) when possible.
set -u
cd "$(dirname "$0")/../.." || exit 2
out=build/bench
mkdir -p "$out/parts" "$out/instr"
rm -f "$out"/parts/*.json "$out"/instr/*.txt
pin=""
if command -v taskset >/dev/null && taskset -c 1 true 2>/dev/null; then pin="taskset -c 1"; fi
for bin in "$out"/bin/*; do
  [ -x "$bin" ] || continue
  name=$(basename "$bin")
  echo "== bench $name ${pin:+(pinned: $pin)}"
  $pin "$bin" --out "$out/parts/$name.json" || echo "bench $name FAILED (exit $?)"
done
if command -v valgrind >/dev/null; then
  echo "== instructions per call (valgrind --tool=callgrind on the -O2 -march=x86-64-v3 build,"
  echo "   difference of a run with 0 and with R calls, divided by R)"
  reps=200
  for bin in "$out"/callgrind-bin/*; do
    [ -x "$bin" ] || continue
    name=$(basename "$bin")
    for stage in $("$bin" --list-instr 2>/dev/null); do
      ir() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" --instr "$stage" --reps "$1" 2>&1 |
             awk '/Collected :/{print $NF} /SIGILL|unhandled instruction/{print "sigill"; exit}' | tail -n 1; }
      a=$(ir 0); b=$(ir $reps)
      if [ "$a" = sigill ] || [ "$b" = sigill ]; then
        echo "  $stage: valgrind cannot run this binary (unsupported instruction)"
      elif [ -n "$a" ] && [ -n "$b" ]; then
        per=$(( (b - a) / reps ))
        printf '  %-22s %8d instructions per call\n' "$stage" "$per"
        echo "$stage $per" >> "$out/instr/$name.txt"
      else
        echo "  $stage: callgrind gave no count"
      fi
    done
  done
else
  echo "valgrind not installed: no instruction counts"
fi
python3 - "$out" <<'PY'
import json, os, sys, glob
out = sys.argv[1]
merged = {}
instr = {}
for f in glob.glob(os.path.join(out, "instr", "*.txt")):
    for line in open(f):
        k, v = line.split()
        instr[k] = int(v)
for f in sorted(glob.glob(os.path.join(out, "parts", "*.json"))):
    d = json.load(open(f))
    m = merged.setdefault(d["file"], {})
    for k, v in d["stages"].items():
        if k in instr: v["instructions"] = instr[k]
        m[k] = v
    for k, v in d.get("values", {}).items():
        m[k] = v
for name, m in merged.items():
    path = os.path.join(out, name + ".json")
    json.dump(m, open(path, "w"), indent=2, sort_keys=True)
    print("wrote", path)
PY
