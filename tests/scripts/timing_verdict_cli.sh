#!/usr/bin/env bash
# omnileap-fw-sim --timing --code-instr: the profile is read before the run
# (a missing file or a malformed line is refused naming the path, the line
# and the OS error, no measurement run), and the verdict's parts that do not
# depend on the machine: a stage whose profiled worst case cannot fit its
# budget gives "code_over" and exit 1 whatever the machine did; a stage
# missing from the profile is no claim that the code fits (code_over too);
# the JSON carries verdict, machine (probe, wake-up), each stage's
# code_worst_instructions / code_worst_ns and the overrun attribution.
# code_fits vs machine_limited depends on the machine: not asserted here.
set -u
BIN=${OMNILEAP_BIN:-build/bin}/omnileap-fw-sim
[ -x "$BIN" ] || { echo "timing_verdict_cli: $BIN not built"; exit 1; }
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$BIN" --help | grep -q -- "--code-instr FILE" || fail "--help does not document --code-instr"
"$BIN" --help | grep -q "5 machine limited" || fail "--help does not document exit 5"
"$BIN" --sim --code-instr x >/dev/null 2>"$tmp/e"; [ $? -eq 2 ] || fail "--code-instr without --timing accepted"

"$BIN" --timing 10 --no-rt --code-instr "$tmp/none.txt" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || fail "missing profile: exit $rc"
grep -q "$tmp/none.txt: No such file or directory" "$tmp/e" || { cat "$tmp/e"; fail "missing profile: message"; }
[ -s "$tmp/o" ] && fail "missing profile: a measurement ran"

printf '# comment\nstage can_rx runs 10 max 100\n' > "$tmp/bad.txt"
"$BIN" --timing 10 --no-rt --code-instr "$tmp/bad.txt" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || fail "malformed profile: exit $rc"
grep -q "$tmp/bad.txt:2: expected 'stage NAME runs N max M mean X'" "$tmp/e" || { cat "$tmp/e"; fail "malformed profile: message"; }
printf 'stage can_rx runs 10 max 100 mean 200\ntick runs 1 max 1 mean 1\n' > "$tmp/bad2.txt"
"$BIN" --timing 10 --no-rt --code-instr "$tmp/bad2.txt" >"$tmp/o" 2>"$tmp/e"
grep -q "$tmp/bad2.txt:1: runs >= 1 and 0 < mean <= max" "$tmp/e" || { cat "$tmp/e"; fail "mean > max accepted"; }

profile() {  # control's max instructions
  for s in can_rx estimate plan safety can_tx log monitor; do echo "stage $s runs 100 max 2000 mean 1000"; done
  [ -n "$1" ] && echo "stage control runs 100 max $1 mean 1000"
  echo "tick runs 100 max 20000 mean 9000"
}
# 1e12 instructions cannot fit 200 us at any rate a machine has.
profile 1000000000000 > "$tmp/over.txt"
"$BIN" --timing 300 --no-rt --code-instr "$tmp/over.txt" --json "$tmp/over.json" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || { cat "$tmp/o" "$tmp/e"; fail "code over: exit $rc, not 1"; }
grep -q "^verdict: code_over" "$tmp/o" || fail "code over: no verdict line"
grep -q "omnileap-fw-sim: verdict code_over (exit 1)" "$tmp/e" || fail "code over: stderr"
python3 - "$tmp/over.json" <<'PY' || fail "code over: JSON"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["verdict"] == "code_over", j["verdict"]
assert j["verdict_exit"] == 1
c = j["code"]["stages"]["control"]
assert c["code_worst_instructions"] == 1000000000000, c
assert c["code_worst_ns"] > c["budget_ns"], c
assert j["code"]["stages"]["can_rx"]["code_worst_instructions"] == 2000
assert j["code"]["tick_code_worst_instructions"] == 20000
m = j["machine"]
assert m["probe"]["samples"] == 300 and m["wakeup"]["samples"] == 300, m
assert m["wakeup"]["median_ns"] >= 0 and m["probe"]["median_ns"] > 0
assert isinstance(m["pmu"], bool) and m["pmu_note"]
a = j["overrun_attribution"]
assert a["code"] + a["machine"] == a["overruns"], a
assert all(o["cause"] in ("code", "machine") for o in a["first"])
PY

profile "" > "$tmp/missing.txt"
"$BIN" --timing 300 --no-rt --code-instr "$tmp/missing.txt" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || fail "stage missing from the profile: exit $rc, not 1"
grep -q "control .*not in the profile" "$tmp/o" || fail "stage missing: not said"
grep -q "^verdict: code_over" "$tmp/o" || fail "stage missing: verdict"

# Without a profile: no verdict, the wall-clock exit status as before (0 or 3).
"$BIN" --timing 300 --no-rt --json "$tmp/plain.json" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "no profile: exit $rc"
grep -q "^verdict: unmeasured" "$tmp/o" || fail "no profile: verdict line"
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["verdict"]=="unmeasured"' "$tmp/plain.json" || fail "no profile: JSON"
echo "timing_verdict_cli: ok"
