#!/usr/bin/env bash
# The firmware binaries' command lines. The robot binary omnileap-fw: --help,
# bad options (exit 2, a message naming the option), a SocketCAN interface
# and an SLCAN adapter that do not exist on this host (exit 1, named). The
# host tool omnileap-fw-sim: --help, a short --timing run against the
# built-in model writing JSON with the required keys, bad options, and the
# announcements of a slowed wall tick and of a counted overrun policy.
set -u
FW=${OMNILEAP_BIN:-build/bin}/omnileap-fw
BIN=${OMNILEAP_BIN:-build/bin}/omnileap-fw-sim
for b in "$FW" "$BIN"; do
  [ -x "$b" ] || { echo "omnileap_fw_cli: $b not built"; exit 1; }
done
if ! command -v python3 >/dev/null; then
  echo "python3 not found: cannot check the JSON"; exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# --help: exit 0; the robot binary names its bus, program, run-length and
# logging options, the host tool the model and timing options.
out=$("$FW" --help) || fail "omnileap-fw --help exited non-zero"
for w in --can --slcan --program --ticks --tick-us --no-overrun-safe --startup-hold --log-can --log-csv --log-lossy-ok --priority --no-rt "Exit status" "4 log incomplete"; do
  grep -q -- "$w" <<<"$out" || fail "omnileap-fw --help does not mention $w"
done
out=$("$BIN" --help) || fail "omnileap-fw-sim --help exited non-zero"
for w in --sim --program --fast --timing --paced --stress --json --log-can --log-csv --log-lossy-ok --fault --tick-us "Exit status" "4 log incomplete"; do
  grep -q -- "$w" <<<"$out" || fail "omnileap-fw-sim --help does not mention $w"
done

# Robot binary, bad usage: exit 2 with a message. Host-only options are
# refused by name (the robot binary links no model).
for args in "" "--bogus" "--can" "--sim" "--timing 10" "--can vcan0 --slcan /dev/null" "--can a,b,c,d,e,f" \
    "--can vcan0,,vcan2" "--can vcan0 --tick-us 999" "--can vcan0 --program 0:abc" "--can vcan0 --dwell 99"; do
  # shellcheck disable=SC2086
  "$FW" $args >"$tmp/o" 2>"$tmp/e"; rc=$?
  [ $rc -eq 2 ] || fail "omnileap-fw '$args' exited $rc, not 2"
  [ -s "$tmp/e" ] || fail "omnileap-fw '$args' printed no message"
done
"$FW" --bogus 2>&1 | grep -q "^omnileap-fw: unknown option '--bogus' (try --help)$" || fail "omnileap-fw --bogus message"
"$FW" --sim 2>&1 | grep -q "omnileap-fw-sim" || fail "omnileap-fw --sim does not point to omnileap-fw-sim"
"$FW" --can vcan0 --program "0:abc" 2>&1 | grep -q "jump 1" || fail "omnileap-fw --program message does not name the jump"
"$FW" --can a,b,c,d,e,f 2>&1 | grep -q "at most 5 buses" || fail "omnileap-fw: too many buses message"
# An SLCAN adapter that does not exist: exit 1, named.
"$FW" --slcan "$tmp/no-such-tty" --ticks 10 >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || fail "omnileap-fw --slcan <missing> exited $rc, not 1"
grep -q "no-such-tty (bus 0)" "$tmp/e" || { cat "$tmp/e"; fail "--slcan message does not name the device and bus"; }

# --timing 3000 --sim --json: a JSON with the required keys. The exit status
# is 0 or 3 (3 = a stage's max exceeded its budget, which a loaded shared
# machine can cause); anything else is a failure.
"$BIN" --timing 3000 --sim --no-rt --json "$tmp/t.json" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] || [ $rc -eq 3 ] || { cat "$tmp/err"; fail "--timing exited $rc"; }
grep -q "can_rx" "$tmp/out" || fail "--timing printed no stage table"
python3 - "$tmp/t.json" <<'PY' || fail "JSON check"
import json, sys
j = json.load(open(sys.argv[1]))
need_stage = ["budget_ns", "min_ns", "median_ns", "p99_ns", "p999_ns", "max_ns", "overruns"]
stages = j["stages"]
order = ["can_rx", "estimate", "plan", "control", "safety", "can_tx", "log", "monitor"]
assert list(stages.keys()) == order, list(stages.keys())
edges = j["hist_edges_ns"]
assert all(a < b for a, b in zip(edges, edges[1:])), "histogram edges not increasing"
for name, s in stages.items():
    for k in need_stage:
        assert k in s, "%s: %s missing" % (name, k)
    assert s["min_ns"] <= s["median_ns"] <= s["p99_ns"] <= s["p999_ns"] <= s["max_ns"], name
    assert s["budget_ns"] > 0, name
    # the histogram holds every run, and the max lies in its last non-empty bin
    h = s["hist"]
    assert len(h) == len(edges) + 1, name
    assert sum(h) == s["runs"], (name, sum(h), s["runs"])
    last = max(i for i, c in enumerate(h) if c > 0)
    lo = 0 if last == 0 else edges[last - 1]
    hi = edges[last] if last < len(edges) else float("inf")
    assert lo <= s["max_ns"] < hi, (name, lo, s["max_ns"], hi)
    assert 0 <= s["max_tick"] < 3000, name
# the budgets of one tick fit in the period minus the 300 us margin
assert sum(s["budget_ns"] for s in stages.values()) <= 700000
for k in ["median_ns", "max_ns", "jitter_max_ns", "missed"]:
    assert k in j["tick"], "tick.%s missing" % k
assert j["ticks"] == 3000, j["ticks"]
for s in ["estimate", "plan", "control"]:
    assert stages[s]["runs"] == 3000, s
assert sum(j["tick"]["hist"]) == 3000
assert "throttle" in j and "placement" in j
assert "model" not in stages, "the model step is not a firmware stage"
PY
# The exit status 3 must agree with the JSON (some max over its budget).
python3 - "$tmp/t.json" $rc <<'PY' || fail "exit status does not match the budgets in the JSON"
import json, sys
j = json.load(open(sys.argv[1])); rc = int(sys.argv[2])
over = any(s["max_ns"] > s["budget_ns"] for s in j["stages"].values())
assert (rc == 3) == over, (rc, over)
PY

# Host tool, bad usage: exit 2 with a message.
for args in "--bogus" "--timing" "--timing abc --sim" "--sim --program 0:abc" "--sim --can vcan0" "" "--sim --paced" \
    "--timing 10 --tick-us 4000" "--sim --fast --tick-us 4000" "--sim --tick-us 999" "--sim --tick-us" "--timing 10 --no-overrun-safe"; do
  # shellcheck disable=SC2086
  "$BIN" $args >"$tmp/o" 2>"$tmp/e"; rc=$?
  [ $rc -eq 2 ] || fail "omnileap-fw-sim '$args' exited $rc, not 2"
  [ -s "$tmp/e" ] || fail "omnileap-fw-sim '$args' printed no message"
done
"$BIN" --bogus 2>&1 | grep -q "unknown option '--bogus'" || fail "--bogus message"
"$BIN" --sim --program "0:abc" 2>&1 | grep -q "jump 1" || fail "--program message does not name the jump"
"$BIN" --timing 10 --tick-us 4000 2>&1 | grep -q -- "--tick-us" || fail "--timing --tick-us message does not name --tick-us"

# --tick-us: a slower wall tick is announced at the start and in the summary
# (50 ticks of 2 ms: 1 ms of robot time each, still in start-up).
"$BIN" --sim --ticks 50 --tick-us 2000 --no-rt >"$tmp/o" 2>"$tmp/e" || { cat "$tmp/e"; fail "--sim --tick-us 2000 exited non-zero"; }
head -1 "$tmp/o" | grep -q "^omnileap-fw-sim: wall tick 2000 us: every tick is still 1000 us of robot time" || fail "--tick-us not announced first"
grep -q "^omnileap-fw-sim: 50 ticks, mode startup, .*tick 2000 us (slowed, --tick-us)" "$tmp/o" || fail "--tick-us summary"
grep -q "safe state never" "$tmp/o" || fail "summary does not say the safe state was never entered"
"$BIN" --sim --ticks 20 --no-overrun-safe --no-rt >"$tmp/o" 2>"$tmp/e" || { cat "$tmp/e"; fail "--sim --no-overrun-safe exited non-zero"; }
head -1 "$tmp/o" | grep -q "^omnileap-fw-sim: --no-overrun-safe: " || fail "--no-overrun-safe not announced first"
grep -q "^omnileap-fw-sim: overrun policy off: it would have forced the safe state [0-9]* times; overruns: can_rx " "$tmp/o" \
  || fail "--no-overrun-safe: no overrun report at the end"

# The robot emulator's command line (tools/omnileap-robot-emu), when built.
EMU=${OMNILEAP_BIN:-build/bin}/omnileap-robot-emu
if [ -x "$EMU" ]; then
  "$EMU" --help | grep -q -- "--slcan-pty" || fail "omnileap-robot-emu --help"
  "$EMU" --help | grep -q -- "--lockstep" || fail "omnileap-robot-emu --help does not name --lockstep"
  for args in "" "--bogus" "--can vcan0" "--slcan-pty --ticks 0" "--can a,b,c,d,e --slcan-pty" "--slcan-pty --ticks"; do
    # shellcheck disable=SC2086
    "$EMU" $args >"$tmp/o" 2>"$tmp/e"; erc=$?
    [ $erc -eq 2 ] || fail "omnileap-robot-emu '$args' exited $erc, not 2"
    [ -s "$tmp/e" ] || fail "omnileap-robot-emu '$args' printed no message"
  done
  # Five SLCAN ptys for 20 ms: their paths, "ready", and a summary.
  "$EMU" --slcan-pty --ticks 20 >"$tmp/o" 2>"$tmp/e" || { cat "$tmp/e"; fail "omnileap-robot-emu --slcan-pty --ticks 20"; }
  [ "$(grep -c '^slcan [0-4] /dev/' "$tmp/o")" -eq 5 ] || fail "robot emulator did not list 5 ptys"
  grep -q "^ready" "$tmp/o" || fail "robot emulator did not print ready"
  grep -q "20 ticks, 0 of 12 motors in motor mode" "$tmp/o" || fail "robot emulator summary"
  # --lockstep without a firmware: the model never ticks (no command set came); SIGTERM ends it.
  "$EMU" --slcan-pty --lockstep >"$tmp/o" 2>"$tmp/e" &
  epid=$!
  sleep 0.5
  kill -TERM $epid; wait $epid; erc=$?
  [ $erc -eq 0 ] || { cat "$tmp/e"; fail "omnileap-robot-emu --lockstep exited $erc after SIGTERM"; }
  grep -q "0 ticks, 0 of 12 motors in motor mode.*lockstep (one tick per command set)" "$tmp/o" || fail "lockstep summary"
fi

# A SocketCAN interface that does not exist here: a clear message naming it.
if ip link show vcan0 >/dev/null 2>&1; then
  echo "vcan0 exists on this host: cannot check the missing-interface message"; exit 77
fi
"$FW" --can vcan0 --ticks 10 >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || fail "omnileap-fw --can vcan0 exited $rc, not 1"
grep -q "vcan0" "$tmp/e" || { cat "$tmp/e"; fail "--can vcan0 message does not name vcan0"; }
echo "omnileap_fw_cli: ok"
