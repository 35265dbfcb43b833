#!/usr/bin/env bash
# Every host binary's outputs when writing fails: standard output on
# /dev/full, a result file on /dev/full, a file over a size limit (ulimit -f
# with SIGXFSZ ignored: write() fails with EFBIG, a full disk without root
# or a loop device), and a path whose directory cannot exist. Each must exit
# non-zero with the path and the OS error, leave no file that looks
# complete (no partial file under the final name, no temporary left, an
# older file of that name untouched), and refuse an unwritable path before
# the run.
set -u
B=${OMNILEAP_BIN:-build/bin}
for t in omnileap-sim omnileap-fw-sim omnileap-fw omnileap-robot-emu qp-solve qp-gen canlog capi-example; do
  [ -x "$B/$t" ] || { echo "write_failures: $B/$t not built"; exit 1; }
done
[ -w /dev/full ] || { echo "skipped: no writable /dev/full"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
# expect <want rc: "nz" or a number> <stderr regex> <label> -- command...
expect() {
  local want=$1 re=$2 label=$3; shift 4
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if { [ "$want" = nz ] && [ $rc -eq 0 ]; } || { [ "$want" != nz ] && [ $rc -ne "$want" ]; }; then
    echo "FAIL: $label: exit $rc, want $want; stderr: $(tail -c 300 "$tmp/err")"; fail=1; return
  fi
  [ -z "$re" ] || grep -Eq -- "$re" "$tmp/err" || { echo "FAIL: $label: stderr does not match /$re/: $(tail -c 300 "$tmp/err")"; fail=1; }
}
# small <KiB> command...: the command with files limited to KiB (EFBIG beyond).
small() { local k=$1; shift; ( trap '' XFSZ; ulimit -f "$k"; exec "$@" ); }
no_leftovers() { # no_leftovers <dir> <label>: no temporary file left behind
  if compgen -G "$1/*.part-*" >/dev/null; then echo "FAIL: $2: temporary file left: $(ls "$1")"; fail=1; fi
}
to_full() { "$@" >/dev/full; }
touch "$tmp/plain"  # a regular file: no directory can be made under it

SIM=("$B/omnileap-sim" --jump 0 0.15 --no-plots --quiet)
# omnileap-sim: JSON and CSV on /dev/full, stdout on /dev/full.
expect 2 "cannot write /dev/full: No space left on device" "sim --json /dev/full" -- "${SIM[@]}" --csv "$tmp/a.csv" --json /dev/full
expect 2 "cannot write /dev/full: No space left on device" "sim --csv /dev/full" -- "${SIM[@]}" --csv /dev/full
expect 2 "omnileap-sim: cannot write standard output: No space left on device" "sim > /dev/full" -- to_full "${SIM[@]}" --csv "$tmp/b.csv"
# The CSV over 64 KiB: EFBIG, and the older file of that name is kept as it was.
echo old >"$tmp/c.csv"
expect 2 "cannot write $tmp/c.csv: File too large" "sim --csv over ulimit -f 64" -- small 64 "${SIM[@]}" --csv "$tmp/c.csv"
[ "$(cat "$tmp/c.csv")" = old ] || { echo "FAIL: a failed CSV replaced the older file"; fail=1; }
no_leftovers "$tmp" "sim --csv over the limit"
# An unwritable path is refused before the run: no "simulated" line on stdout.
expect 2 "cannot write $tmp/plain/x.json: Not a directory" "sim --json under a file" -- "${SIM[@]}" --csv "$tmp/d.csv" --json "$tmp/plain/x.json"
grep -q simulated "$tmp/out" && { echo "FAIL: sim ran before refusing the JSON path"; fail=1; }
expect 2 "cannot write plots into $tmp/plain/plots" "sim --plots under a file" -- "$B/omnileap-sim" --jump 0 0.15 --quiet --csv "$tmp/e.csv" --plots "$tmp/plain/plots"
# A good run: complete files under their names, no temporaries.
expect 0 "" "sim good run" -- "${SIM[@]}" --csv "$tmp/g.csv" --json "$tmp/g.json"
[ -s "$tmp/g.csv" ] && [ -s "$tmp/g.json" ] || { echo "FAIL: the good run's files are missing"; fail=1; }
no_leftovers "$tmp" "sim good run"

# qp-gen: --out and --meta on /dev/full and over a limit, stdout on /dev/full.
expect 1 "cannot write /dev/full: No space left on device" "qp-gen --out /dev/full" -- "$B/qp-gen" --count 100 --out /dev/full
expect 1 "cannot write /dev/full" "qp-gen --meta /dev/full" -- "$B/qp-gen" --count 100 --out "$tmp/q.txt" --meta /dev/full
expect 1 "cannot write standard output: No space left on device" "qp-gen > /dev/full" -- to_full "$B/qp-gen" --count 100
expect 1 "cannot write $tmp/q2.txt: File too large" "qp-gen over ulimit -f 16" -- small 16 "$B/qp-gen" --count 1000 --out "$tmp/q2.txt"
[ ! -e "$tmp/q2.txt" ] || { echo "FAIL: qp-gen left a partial q2.txt"; fail=1; }
no_leftovers "$tmp" "qp-gen"
"$B/qp-gen" --count 20 --out "$tmp/qp.txt" || { echo "FAIL: qp-gen good run"; fail=1; }

# qp-solve and canlog: standard output.
expect 2 "qp-solve: cannot write standard output: No space left on device" "qp-solve > /dev/full" -- to_full "$B/qp-solve" "$tmp/qp.txt"
printf '(1.000000) can0 001#00\n(1.001000) can1 002#0102\n# a comment\n' >"$tmp/good.log"
for sub in cat decode stats; do
  expect 2 "canlog: cannot write standard output: No space left on device" "canlog $sub > /dev/full" -- to_full "$B/canlog" $sub "$tmp/good.log"
done

# omnileap-fw-sim: the --timing JSON, stdout; omnileap-robot-emu: stdout.
expect 1 "cannot write /dev/full: No space left on device" "fw-sim --timing --json /dev/full" -- "$B/omnileap-fw-sim" --timing 300 --no-rt --json /dev/full
expect 1 "cannot write $tmp/plain/t.json: Not a directory" "fw-sim --json under a file" -- "$B/omnileap-fw-sim" --timing 300 --no-rt --json "$tmp/plain/t.json"
grep -q "stage" "$tmp/out" && { echo "FAIL: fw-sim measured before refusing the JSON path"; fail=1; }
expect 1 "omnileap-fw-sim: cannot write standard output: No space left on device" "fw-sim > /dev/full" -- to_full "$B/omnileap-fw-sim" --sim --fast --no-rt --ticks 200
expect 1 "omnileap-robot-emu: cannot write standard output: No space left on device" "robot-emu > /dev/full" -- to_full "$B/omnileap-robot-emu" --slcan-pty --ticks 5 --quiet

expect 1 "capi-example: cannot write standard output: No space left on device" "capi-example > /dev/full" -- to_full "$B/capi-example" 0 0.1

# --help on /dev/full: every binary, the robot binary too (checked at exit).
for t in omnileap-sim omnileap-fw-sim omnileap-fw omnileap-robot-emu qp-solve qp-gen canlog capi-example; do
  expect nz "$t: cannot write standard output: No space left on device" "$t --help > /dev/full" -- to_full "$B/$t" --help
done

[ $fail -eq 0 ] && echo "write_failures: every failed write reported with the path and the OS error, exit non-zero"
exit $fail
