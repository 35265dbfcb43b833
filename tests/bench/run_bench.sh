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
# callgrind_dumps LABEL BIN MODE SIDEFILE SUMMARY_PY SUMMARY_OUT: runs BIN MODE
# SIDEFILE under callgrind, one dump per unit of work; the dumps (~50 KB
# each) stream through a pipe (callgrind reopens its output file for every
# dump: /dev/fd/3 is the pipe), only each dump's "summary:" line is kept, and
# SUMMARY_PY turns the summaries plus BIN's side file into SUMMARY_OUT.
callgrind_dumps() {
  local label=$1 bin=$2 mode=$3 side=$4 summary_py=$5 summary_out=$6
  local base="$out/$label"
  rm -f "$base.summaries" "$side"
  { valgrind --tool=callgrind --collect-atstart=no --combine-dumps=yes --dump-line=no \
      --callgrind-out-file=/dev/fd/3 "$bin" "$mode" "$side" 3>&1 >/dev/null 2>&1; \
    echo "exit $?" >&2; } 2> "$base.status" | grep '^summary:' > "$base.summaries"
  if grep -q '^exit 0$' "$base.status"; then
    python3 "$summary_py" "$base.summaries" "$side" "$summary_out" || echo "$label summary FAILED"
  else
    echo "$label $mode under callgrind FAILED ($(cat "$base.status"))"
  fi
}
# The firmware's worst tick in instructions (tests/bench/fw_tick): every
# tick of a start-up plus the eight directions, each its own callgrind dump
# with collection on inside app.tick() only. Preemption cannot change these.
fwt="$out/callgrind-bin/fw_tick"
if command -v valgrind >/dev/null && [ -x "$fwt" ]; then
  echo "== firmware tick instructions, tick by tick (valgrind --tool=callgrind, one dump per tick)"
  callgrind_dumps fw_tick "$fwt" --per-tick-instr "$out/fw_tick.phases" \
    tests/bench/fw_tick/tick_instr_summary.py "$out/parts/fw_tick_instr.json"
fi
# The same, stage by stage (one dump per stage run, the program of
# omnileap-fw-sim --timing): the profile that --timing --code-instr turns into
# each stage's worst case in time (build/bench/stage_instructions.txt). The
# release build of fw_tick: the same compiled code as omnileap-fw-sim, so the
# instruction rate measured there applies to these counts.
fws="$out/bin/fw_tick"
if command -v valgrind >/dev/null && [ -x "$fws" ]; then
  echo "== firmware stage instructions, run by run (valgrind --tool=callgrind, one dump per stage run)"
  callgrind_dumps fw_stage "$fws" --per-stage-instr "$out/fw_stage.segments" \
    tests/bench/fw_tick/stage_instr_summary.py "$out/stage_instructions.txt"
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
