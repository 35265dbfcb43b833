#!/usr/bin/env bash
# The firmware's logs (firmware/runtime/logger, the same in omnileap-fw and
# omnileap-fw-sim): an unwritable log refused before the run (exit 1, path
# and OS error; the robot binary before it touches a bus); a complete run
# (exit 0, nothing lost, every frame and row in the files); a FIFO nobody
# reads and SIGINT: the run still ends (guarded at 10 s; the logger gives up
# after 0.5 s) with the counts and exit 4, or 0 with --log-lossy-ok; a slow
# reader: the loss counted, a comment at each gap whose counts add up, the
# file parsed by canlog and by can-utils (log2asc; canplayer when this
# kernel has SocketCAN) with every written frame in it.
set -u
BIN=${OMNILEAP_BIN:-build/bin}/omnileap-fw-sim
FW=${OMNILEAP_BIN:-build/bin}/omnileap-fw
CANLOG=${OMNILEAP_BIN:-build/bin}/canlog
for b in "$BIN" "$FW" "$CANLOG"; do
  [ -x "$b" ] || { echo "fw_logs: $b not built"; exit 1; }
done
command -v python3 >/dev/null || { echo "python3 not found"; exit 77; }
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
RUN=(--sim --no-rt)

# Waits for pid to exit, at most $2 tenths of a second; fails otherwise.
waitExit() {
  local pid=$1 n=$2
  for _ in $(seq "$n"); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  return 1
}

# A reader of FIFO $1 that opens it at once and never reads (until killed).
stalledReader() {
  python3 -c 'import os,sys,time
fd = os.open(sys.argv[1], os.O_RDONLY | os.O_NONBLOCK)
open(sys.argv[2], "w").close()
time.sleep(300)' "$1" "$2" &
  pids+=($!)
  for _ in $(seq 100); do [ -e "$2" ] && return 0; sleep 0.05; done
  fail "FIFO reader did not start"
}

# 1. Unwritable logs: refused before the run.
for opt in --log-can --log-csv; do
  "$BIN" "${RUN[@]}" --fast --ticks 200 $opt /dev/full >"$tmp/o" 2>"$tmp/e"; rc=$?
  [ $rc -eq 1 ] || fail "$opt /dev/full exited $rc, not 1"
  grep -q "/dev/full: No space left on device" "$tmp/e" || { cat "$tmp/e"; fail "$opt /dev/full: no path + OS error"; }
  grep -q "ticks, mode" "$tmp/o" && fail "$opt /dev/full: the run started"
done
"$BIN" "${RUN[@]}" --fast --ticks 200 --log-csv "$tmp" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] && grep -q "$tmp: Is a directory" "$tmp/e" || { cat "$tmp/e"; fail "a directory as --log-csv: rc $rc"; }
"$BIN" "${RUN[@]}" --fast --ticks 200 --log-can "$tmp/no/such/dir/x.log" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] && grep -q "no/such/dir/x.log: No such file or directory" "$tmp/e" || { cat "$tmp/e"; fail "missing directory: rc $rc"; }
mkfifo "$tmp/nobody"
"$BIN" "${RUN[@]}" --fast --ticks 200 --log-can "$tmp/nobody" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] && grep -q "a FIFO with no reader" "$tmp/e" || { cat "$tmp/e"; fail "FIFO without reader: rc $rc"; }
# The robot binary: the log is refused before any bus is opened (the bus here does not exist).
"$FW" --slcan "$tmp/no-such-tty" --ticks 10 --log-can /dev/full >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || fail "omnileap-fw --log-can /dev/full exited $rc"
grep -q "/dev/full: No space left on device" "$tmp/e" || { cat "$tmp/e"; fail "omnileap-fw: /dev/full not named"; }
grep -q "no-such-tty" "$tmp/e" && fail "omnileap-fw opened the buses before checking the log"

# 2. A normal run: every frame in the CAN log; every tick a row or counted.
# On a loaded host a tick can overrun (the first one, cold, often does), and
# the scheduler then skips that tick's log stage: exit 4 with exactly those
# rows counted as skipped and marked in lost_before; nothing else may be lost.
"$BIN" "${RUN[@]}" --fast --ticks 400 --log-can "$tmp/a.log" --log-csv "$tmp/a.csv" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 0 ] || [ $rc -eq 4 ] || { cat "$tmp/e"; fail "a logged run exited $rc"; }
line=$(grep "^logs: " "$tmp/o") || fail "no logs line"
python3 - "$tmp/a.csv" "$tmp/a.log" "$line" $rc <<'PY' || fail "complete run: $line"
import csv, re, sys
rows_csv = list(csv.DictReader(open(sys.argv[1])))
log, line, rc = sys.argv[2], sys.argv[3], int(sys.argv[4])
m = re.match(r"logs: (\d+) frames, (\d+) rows written; lost (\d+) frames \(\d+ ring full, \d+ unwritten\), "
             r"(\d+) rows \((\d+) ring full, (\d+) log stage skipped, (\d+) unwritten\)", line)
frames, rows, lost_f, lost_r, ring_r, skipped, unwr_r = map(int, m.groups())
assert lost_f == 0 and ring_r == 0 and unwr_r == 0, line
assert rows + skipped == 400, line
assert (rc == 4) == (skipped > 0), (rc, line)
assert sum(1 for l in open(log) if l.startswith("(")) == frames
assert len(rows_csv) == rows
t = [int(x["tick"]) for x in rows_csv]
lost = [int(x["lost_before"]) for x in rows_csv]
assert lost[0] == t[0] and all(b - a - 1 == l for a, b, l in zip(t, t[1:], lost[1:]))
assert sum(lost) + (399 - t[-1]) == skipped, (sum(lost), t[-1], skipped)
PY
[ "$(tail -1 "$tmp/a.log")" = "# end of log: complete" ] || fail "a complete log does not say so in its last line"
"$CANLOG" stats "$tmp/a.log" >"$tmp/s" 2>&1 || { cat "$tmp/s"; fail "canlog stats on a complete log"; }

# 2b. A 64 KiB file system (when this user may mount one): the write error
# mid-run is reported with the path, exit 1, and the cut log does not end
# with the "end of log" line.
mkdir "$tmp/small"
if mount -t tmpfs -o size=64k tmpfs "$tmp/small" 2>/dev/null; then
  "$BIN" "${RUN[@]}" --fast --ticks 3000 --log-can "$tmp/small/fw.log" --log-csv "$tmp/small/fw.csv" >"$tmp/o" 2>"$tmp/e"; rc=$?
  tail -1 "$tmp/small/fw.log" | grep -q "end of log" && { umount "$tmp/small"; fail "a cut log ends with the end-of-log line"; }
  umount "$tmp/small"
  [ $rc -eq 1 ] || { cat "$tmp/e"; fail "64 KiB tmpfs: exit $rc, not 1"; }
  grep -q "cannot write $tmp/small/fw.log: No space left on device" "$tmp/e" || { cat "$tmp/e"; fail "64 KiB tmpfs: CAN log error"; }
  grep -q "cannot write $tmp/small/fw.csv: No space left on device" "$tmp/e" || { cat "$tmp/e"; fail "64 KiB tmpfs: CSV error"; }
  grep -Eq "lost [1-9][0-9]* frames \(0 ring full, [1-9][0-9]* unwritten\)" "$tmp/o" || { cat "$tmp/o"; fail "64 KiB tmpfs: unwritten not counted"; }
else
  echo "fw_logs: 64 KiB tmpfs part skipped (mount not permitted here)"
fi

# Parts 3 and 4 need a firmware that fills the log faster than a reader
# drains it. Under ASan + UBSan (make SANITIZE=1 test) on a loaded machine
# it does not reliably: of four runs on a shared 2-core VM one passed; in
# the others the ring never filled, the pipe was not full within 1 s, and
# the control stage overran its budget into the safe state. The normal
# build (make test) runs them.
case ${OMNILEAP_VARIANT:-} in *asan*)
  echo "fw_logs: stalled- and slow-reader parts not run under ASan (the instrumented firmware may not outrun the reader; make test runs them)"
  echo "fw_logs: ok"; exit 0 ;;
esac

# 3. A FIFO nobody reads, then SIGINT: the run ends, with the counts, exit 4.
mkfifo "$tmp/f"
stalledReader "$tmp/f" "$tmp/ready"
"$BIN" "${RUN[@]}" --ticks 100000 --log-can "$tmp/f" >"$tmp/o" 2>"$tmp/e" &
fwpid=$!
pids+=($fwpid)
sleep 1
kill -INT $fwpid
waitExit $fwpid 100 || fail "omnileap-fw-sim did not exit within 10 s of SIGINT with a stalled FIFO reader"
wait $fwpid; rc=$?
[ $rc -eq 4 ] || { cat "$tmp/o" "$tmp/e"; fail "stalled FIFO: exit $rc, not 4 (log incomplete)"; }
grep -q "log incomplete: [1-9][0-9]* frames" "$tmp/e" || { cat "$tmp/e"; fail "stalled FIFO: no 'log incomplete' message"; }
grep -Eq "^logs: [0-9]+ frames.* lost [1-9][0-9]* frames \([0-9]+ ring full, [1-9][0-9]* unwritten\)" "$tmp/o" \
  || { cat "$tmp/o"; fail "stalled FIFO: the unwritten frames are not counted"; }
grep -q "ticks, mode" "$tmp/o" || fail "stalled FIFO: no run summary"
# The same FIFO again, its pipe filled up to the last byte: not even the
# first line can be written, so the run is refused before it starts.
python3 -c 'import os,sys
fd = os.open(sys.argv[1], os.O_WRONLY | os.O_NONBLOCK)
try:
    while True: os.write(fd, b"#" * 4096)
except BlockingIOError: pass
try:
    while True: os.write(fd, b"#")
except BlockingIOError: pass' "$tmp/f" || fail "could not fill the FIFO"
"$BIN" "${RUN[@]}" --ticks 100 --log-can "$tmp/f" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] && grep -q "nothing could be written in 1000 ms" "$tmp/e" || { cat "$tmp/e"; fail "full FIFO: rc $rc"; }
# A fresh one with --log-lossy-ok: the loss is reported, the exit status is 0.
mkfifo "$tmp/f2"
stalledReader "$tmp/f2" "$tmp/ready3"
"$BIN" "${RUN[@]}" --ticks 100000 --log-can "$tmp/f2" --log-lossy-ok >"$tmp/o" 2>"$tmp/e" &
fwpid=$!
pids+=($fwpid)
sleep 1
kill -TERM $fwpid
waitExit $fwpid 100 || fail "did not exit within 10 s of SIGTERM"
wait $fwpid; rc=$?
[ $rc -eq 0 ] || { cat "$tmp/e"; fail "--log-lossy-ok: exit $rc, not 0"; }
grep -q "(accepted: --log-lossy-ok)" "$tmp/e" || fail "--log-lossy-ok: the loss is not reported"

# 4. A reader that stalls for 1.5 s after its first bytes, then reads at
# full speed (cat), of a run faster than real time (--fast, 200000 ticks:
# several seconds even on a fast idle machine, so the run outlasts the stall
# plus the logger's 0.5 s stop budget): the ring overflows while the reader
# stalls, the logger catches up, and the gap is marked where it happened.
mkfifo "$tmp/g"
python3 -c 'import fcntl,os,sys,time
fd = os.open(sys.argv[1], os.O_RDONLY | os.O_NONBLOCK)
fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) & ~os.O_NONBLOCK)
open(sys.argv[3], "w").close()
out = os.open(sys.argv[2], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
while True:
    b = os.read(fd, 65536)
    if b: break
    time.sleep(0.01)  # no writer yet
os.write(out, b)
time.sleep(1.5)
os.dup2(fd, 0)
os.dup2(out, 1)
os.execvp("cat", ["cat"])' "$tmp/g" "$tmp/slow.log" "$tmp/ready2" &
rdpid=$!
pids+=($rdpid)
for _ in $(seq 100); do [ -e "$tmp/ready2" ] && break; sleep 0.05; done
"$BIN" "${RUN[@]}" --fast --ticks 200000 --log-can "$tmp/g" --log-csv "$tmp/slow.csv" >"$tmp/o" 2>"$tmp/e"; rc=$?
waitExit $rdpid 100 || fail "the slow reader did not see the end of the FIFO"
[ $rc -eq 4 ] || { cat "$tmp/o" "$tmp/e"; fail "stalled reader: exit $rc, not 4"; }
line=$(grep "^logs: " "$tmp/o")
echo "fw_logs: $line"
python3 - "$tmp/slow.log" "$line" <<'PY' || fail "slow reader: gap comments do not add up"
import re, sys
log, line = sys.argv[1], sys.argv[2]
m = re.match(r"logs: (\d+) frames, \d+ rows written; lost (\d+) frames \((\d+) ring full, (\d+) unwritten\)", line)
written, lost, ring, unwritten = map(int, m.groups())
assert ring > 0, "no ring overflow: the test did not stress the logger (%s)" % line
records, marked, gaps, bad = 0, 0, 0, 0
for l in open(log, "rb").read().decode().split("\n")[:-1]:
    if l.startswith("("): records += 1
    elif l.startswith("# lost "):
        marked += int(l.split()[2]); gaps += 1
    elif not l.startswith("#"): bad += 1
assert bad == 0, bad
assert records == written, (records, written)
# Frames lost to the full ring are all marked, unless the stop budget ran
# out before the closing comment could be written (then they are unwritten).
assert marked == ring or (unwritten > 0 and marked <= ring), (marked, ring, unwritten)
assert gaps >= 1
print("stalled reader: %d frames written, %d marked lost in %d gaps, %d unwritten" % (records, marked, gaps, unwritten))
PY
"$CANLOG" stats "$tmp/slow.log" >"$tmp/s" 2>&1 || { cat "$tmp/s"; fail "canlog stats does not accept the gap comments"; }
grep -Eq "[1-9][0-9]* comments" "$tmp/s" || { cat "$tmp/s"; fail "canlog stats does not count the gap comments"; }
recs=$(grep -c '^(' "$tmp/slow.log")
asc=$(log2asc -I "$tmp/slow.log" sim0 sim1 sim2 sim3 sim4 2>/dev/null | grep -Ec ' (Rx|Tx) ')
[ "$asc" -eq "$recs" ] || fail "log2asc read $asc of the $recs frames (comment lines not skipped?)"
python3 - "$tmp/slow.csv" <<'PY' || fail "slow reader: CSV gaps"
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
t = [int(x["tick"]) for x in r]
lost = [int(x["lost_before"]) for x in r]
assert all(b - a - 1 == l for a, b, l in zip(t, t[1:], lost[1:])), "lost_before does not match the tick jumps"
PY
if canplayer -I /dev/null 2>&1 | grep -q "Address family not supported"; then
  # What canplayer does with them is documented in its own help text.
  canplayer -h 2>&1 | grep -q "Lines in the logfile not beginning with '(' (start of timestamp) are ignored" \
    || fail "canplayer's help no longer says it skips lines not starting with '('"
  echo "fw_logs: canplayer not run (no SocketCAN in this kernel; its help says it skips comment lines); log2asc and canlog read the gap comments"
else
  canplayer -t -I "$tmp/slow.log" stdout=sim0 >"$tmp/cp" 2>&1 || { cat "$tmp/cp"; fail "canplayer refused the log"; }
fi
echo "fw_logs: ok"
