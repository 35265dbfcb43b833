#!/usr/bin/env bash
# omnileap-replay bus: the firmware side of a golden log (the stand: the
# enter-motor-mode frames and 2300 ticks of commands) played at its recorded
# timing onto five SLCAN ptys drives omnileap-robot-emu: all 12 motors enter
# motor mode and the emulator receives every one of the 27,600 command
# frames. The lateness figures are printed, not asserted (no timing in tests).
set -u
cd "$(dirname "$0")/../.." || exit 2
bin=${OMNILEAP_BIN:-build/test/mini_cheetah/bin}
command -v xz >/dev/null || { echo "replay_bus_slcan: SKIP: xz not found (xz-utils)"; exit 77; }
tmp=$(mktemp -d)
epid=
trap '[ -n "$epid" ] && kill -TERM $epid 2>/dev/null; rm -rf "$tmp"' EXIT
fail() { echo "replay_bus_slcan: FAIL: $*"; exit 1; }
xz -dc tests/data/replay/stand.log.xz > "$tmp/stand.log"
"$bin/omnileap-robot-emu" --slcan-pty >"$tmp/e.out" 2>"$tmp/e.err" &
epid=$!
for _ in $(seq 100); do grep -q '^ready' "$tmp/e.out" && break; sleep 0.1; done
grep -q '^ready' "$tmp/e.out" || { cat "$tmp/e.err"; echo "replay_bus_slcan: SKIP: no ptys for the emulator"; exit 77; }
ptys=$(awk '/^slcan /{printf "%s%s", sep, $3; sep=","}' "$tmp/e.out")
"$bin/omnileap-replay" bus "$tmp/stand.log" --slcan "$ptys" >"$tmp/r.out" 2>"$tmp/r.err"
rc=$?
sleep 0.2
kill -TERM $epid; wait $epid; epid=
cat "$tmp/r.out"
grep "^omnileap-robot-emu:" "$tmp/e.out"
[ $rc -eq 0 ] || { cat "$tmp/r.err"; fail "omnileap-replay bus exited $rc"; }
grep -q "27612 frames sent (fw side" "$tmp/r.out" || fail "not the 27612 frames of the firmware side"
# The lateness summary is consistent (not a timing assertion): the median and
# the p99 lie between 0 and the max, in order, and the drift, a difference of
# two medians of the same wake-ups, cannot exceed the max in size.
python3 - "$tmp/r.out" <<'PY' || fail "inconsistent lateness summary: $(grep -o 'lateness of .*' "$tmp/r.out")"
import re, sys
t = open(sys.argv[1]).read()
m = re.search(r"max (\d+) us.*first pass: median ([-\d.]+) us, p99 (\d+) us, drift ([-+\d.]+) us over ([\d.]+) s", t)
assert m, "no summary"
mx, med, p99, drift, span = (float(x) for x in m.groups())
assert 0 <= med <= p99 <= mx, (med, p99, mx)
assert abs(drift) <= mx, (drift, mx)
assert 2.2 < span < 2.4, span   # the stand log's 2.3 s
PY
grep -q "12 of 12 motors in motor mode, 27600 command frames" "$tmp/e.out" || fail "the emulator did not get every motor into motor mode and every command"
# Only the buses and IDs asked for: the IMU bus has none of the firmware's frames.
"$bin/omnileap-replay" bus "$tmp/stand.log" --slcan a,b,c,d,e --bus 4 >"$tmp/r.out" 2>&1
[ $? -eq 1 ] && grep -q "no frame left after the filters" "$tmp/r.out" || fail "--bus 4 on the firmware side: not refused as empty"
echo "replay_bus_slcan: ok"
