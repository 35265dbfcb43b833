#!/usr/bin/env bash
# The firmware's worst-case timing report in one command: the back-to-back
# stress run (stage costs) and the paced 1 kHz run (tick jitter), each with
# the other core loaded, written as JSON plus a gnuplot PNG of the per-stage
# latency histograms.
#
#   tools/omnileap-fw-sim/timing_report.sh [--ticks N] [--paced-ticks N] [--out DIR] [--bin FILE]
#                                          [--code-instr FILE] [--no-cyclictest]
#
#   --ticks N        ticks of the back-to-back run (default 1000000)
#   --paced-ticks N  ticks of the paced run at 1 kHz (default 60000 = 1 minute)
#   --out DIR        output directory (default build/timing)
#   --bin FILE       the binary (default build/bin/omnileap-fw-sim, built with make if missing)
#   --code-instr F   the per-stage instruction profile (default build/bench/stage_instructions.txt
#                    when it exists, written by make bench): both runs then give the verdict
#   --no-cyclictest  skip the comparison run of rt-tests' cyclictest
#
# Writes DIR/{stress,paced}.{json,txt,png} and DIR/{stress,paced}.dat (the
# histograms as columns); after the paced run, cyclictest on the same CPU at
# the same priority with the other core loaded as long (DIR/cyclictest.txt),
# its wake-up latency printed beside the timing check's own. Run it from the
# repository root on a quiet machine for the figures that go in the README.
# Exit 0 when both runs kept every stage inside its budget (with a profile:
# the code fits and no overrun was the code's), 5 with a profile when the
# code fits but the machine does not, 3 without one when a run exceeded a
# budget (the reports are still written), 1 when the code does not fit or
# on any other failure, 2 on bad usage.
set -u
usage() { sed -n 2,27p "$0" | sed 's/^# \{0,1\}//'; }
ticks=1000000; paced=60000; out=build/timing; bin=build/bin/omnileap-fw-sim
prof=build/bench/stage_instructions.txt; prof_given=0; cyc=1
while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h) usage; exit 0 ;;
    --ticks) ticks=${2:?--ticks needs a value}; shift 2 ;;
    --paced-ticks) paced=${2:?--paced-ticks needs a value}; shift 2 ;;
    --out) out=${2:?--out needs a value}; shift 2 ;;
    --bin) bin=${2:?--bin needs a value}; shift 2 ;;
    --code-instr) prof=${2:?--code-instr needs a value}; prof_given=1; shift 2 ;;
    --no-cyclictest) cyc=0; shift ;;
    *) echo "timing_report.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
for n in "$ticks" "$paced"; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "timing_report.sh: tick counts are whole numbers >= 1, not '$n'" >&2; exit 2; }
done
if [ ! -x "$bin" ]; then
  make -j2 "$bin" || { echo "timing_report.sh: cannot build $bin" >&2; exit 1; }
fi
command -v python3 >/dev/null || { echo "timing_report.sh: python3 is needed for the histogram data" >&2; exit 1; }
mkdir -p "$out" || exit 1
profargs=()
if [ -f "$prof" ]; then profargs=(--code-instr "$prof")
elif [ $prof_given -eq 1 ]; then echo "timing_report.sh: --code-instr $prof: no such file" >&2; exit 2
else echo "timing_report.sh: no $prof (make bench writes it): no verdict, wall-clock maxima only" >&2
fi

worst=0
run() {  # name, args...
  local name=$1; shift
  echo "== $name: $bin $* --json $out/$name.json" >&2
  "$bin" "$@" "${profargs[@]}" --json "$out/$name.json" > "$out/$name.txt"
  local rc=$?
  cat "$out/$name.txt"
  case $rc in
    0) ;;
    3) echo "timing_report.sh: $name: a stage's max exceeded its budget (exit 3)" >&2; [ $worst -eq 0 ] && worst=3 ;;
    5) echo "timing_report.sh: $name: the code fits, the machine does not (exit 5)" >&2; [ $worst -ne 1 ] && worst=5 ;;
    1) if [ ${#profargs[@]} -gt 0 ] && grep -q '^verdict: code_over' "$out/$name.txt"; then
         echo "timing_report.sh: $name: the code does not fit its budgets (exit 1)" >&2; worst=1
       else echo "timing_report.sh: $name: omnileap-fw-sim exited 1" >&2; exit 1; fi ;;
    *) echo "timing_report.sh: $name: omnileap-fw-sim exited $rc" >&2; exit 1 ;;
  esac
  python3 - "$out/$name.json" "$out/$name.dat" <<'PY' || exit 1
import json, sys
j = json.load(open(sys.argv[1]))
edges = j["hist_edges_ns"]
cols = [(n, s["hist"]) for n, s in j["stages"].items()] + [("tick", j["tick"]["hist"]), ("probe", j["probe"]["hist"])]
with open(sys.argv[2], "w") as f:
    f.write("# lower_edge_us " + " ".join(n for n, _ in cols) + "\n")
    lower = [0] + edges  # bin i covers [lower[i], lower[i+1]); the last bin is open
    for i in range(len(lower)):
        lo = max(lower[i], 50) / 1000.0  # log axis: bin 0 drawn from 0.05 us
        f.write("%.4f %s\n" % (lo, " ".join(str(h[i]) for _, h in cols)))
print(" ".join(n for n, _ in cols))
PY
  if command -v gnuplot >/dev/null; then
    local names; names=$(head -1 "$out/$name.dat" | cut -d' ' -f3-)
    local plot="" i=2
    for n in $names; do
      local dt=1; [ $i -gt 9 ] && dt=2  # the default palette has 8 colours: dash the rest
      plot+="${plot:+, }'$out/$name.dat' using 1:(\$$i>0?\$$i:NaN) with steps lw 2 dt $dt title '$n'"
      i=$((i + 1))
    done
    gnuplot <<GP || echo "timing_report.sh: gnuplot failed for $name" >&2
set terminal pngcairo size 1200,700 noenhanced
set output '$out/$name.png'
set title "omnileap-fw-sim $* : per-stage latency histogram"
set logscale xy
set xlabel 'stage run time (us), bins of 2^(1/4)'
set ylabel 'runs'
set grid
set key outside right
plot $plot
GP
  else
    echo "timing_report.sh: gnuplot not installed: no PNG" >&2
  fi
}

run stress --timing "$ticks" --stress
run paced --timing "$paced" --paced --stress
# cyclictest beside it: the same CPU and priority as the control thread, the
# other core loaded, as many 1 ms wake-ups as the paced run had ticks.
if [ $cyc -eq 1 ]; then
  command -v cyclictest >/dev/null || bash tools/install-deps.sh --timing >&2
  if command -v cyclictest >/dev/null; then
    cpu=$(python3 -c 'import json,re,sys; m=re.search(r"on CPU (\d+)", json.load(open(sys.argv[1]))["placement"]); print(m.group(1) if m else 1)' "$out/paced.json")
    other=$(( cpu == 0 ? 1 : 0 ))
    taskset -c "$other" sh -c 'while :; do :; done' & load=$!
    echo "== cyclictest -m -q -a $cpu -p 80 -i 1000 -l $paced -h 20000 (busy loop on CPU $other)" >&2
    cyclictest -m -q -a "$cpu" -p 80 -i 1000 -l "$paced" -h 20000 > "$out/cyclictest.txt" 2>&1
    kill "$load"; wait "$load" 2>/dev/null
    python3 tools/omnileap-fw-sim/cyclictest_compare.py "$out/cyclictest.txt" "$out/paced.json" ||
      echo "timing_report.sh: cyclictest output not understood (see $out/cyclictest.txt)" >&2
  else
    echo "timing_report.sh: cyclictest not installed (bash tools/install-deps.sh --timing): no comparison" >&2
  fi
fi
echo "timing_report.sh: wrote $out/stress.{json,txt,dat,png} and $out/paced.{json,txt,dat,png}" >&2
exit $worst
