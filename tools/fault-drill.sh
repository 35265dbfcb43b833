#!/usr/bin/env bash
# The fault drill table: every fault of omnileap-fw-sim --fault (the
# firmware against the built-in model, in-process, as fast as it runs), each
# at two times (standing before the jump, and in the jump), one run each:
#   fault | at | phase then | safe state at (ticks after) | cause | first damped frame | out-of-limit frames
# Usage: tools/fault-drill.sh [BIN_DIR]   (default build/bin; builds nothing)
# Exit 1 if any run has out-of-limit frames or never reaches a damped frame
# (except the faults listed as tolerated, which must then stay out of the safe state).
set -u
BIN=${1:-build/bin}/omnileap-fw-sim
[ -x "$BIN" ] || { echo "fault-drill: $BIN not built (make build/bin/omnileap-fw-sim)"; exit 1; }

# Program: one 0.15 m forward jump: hand-over from the start-up at ~2.05 s,
# 0.5 s standing, PREPARE from 2.55 s, PUSH 2.70 s, FLIGHT 3.04-3.30 s,
# LANDING to 3.90 s. Each fault at 2.3 s (standing) and 3.1 s (in flight).
PROGRAM="0:0.15"
TIMES="2.3s 3.1s"
FAULTS="drop:motor=4 drop:bus=2 corrupt:bus=1 corrupt:bus=1,rate=0.3 imu:stop imu:nan imu:saturate
busoff:bus=2 busoff:bus=4 delay:motor=7,ms=3 delay:motor=7,ms=8 flood:bus=0,fpt=400 forge:motor=2,q=12.5"
# Faults the firmware is meant to ride through (no safe state): replies 3 ms
# late stay inside the 5-tick reply watchdog.
TOLERATED="delay:motor=7,ms=3"

printf '| fault | at | phase then | safe state at tick (+ticks) | cause | first damped frame | out-of-limit frames |\n'
printf '|---|---|---|---|---|---|---|\n'
bad=0
for f in $FAULTS; do
  for at in $TIMES; do
    spec="$f,at=$at"
    out=$("$BIN" --sim --fast --no-rt --program "$PROGRAM" --ticks 4500 --fault "$spec" 2>&1)
    line=$(grep "drill " <<<"$out" | head -1)
    if [ -z "$line" ]; then
      echo "fault-drill: no drill line for $spec:"; echo "$out"; bad=1; continue
    fi
    fault_tick=$(sed -nE 's/.*fault at tick ([0-9-]+).*/\1/p' <<<"$line")
    phase=$(sed -nE 's/.*fault at tick [0-9-]+ \(phase ([^)]*)\).*/\1/p' <<<"$line")
    safe_tick=$(sed -nE 's/.*safe state at tick ([0-9]+) .*/\1/p' <<<"$line")
    cause=$(sed -nE 's/.*safe state at tick [0-9]+ \((.*) at tick [0-9]+[^;]*\); first damped.*/\1/p;s/.*safe state at tick [0-9]+ \((.*) at tick [0-9]+[^;]*\); no damped.*/\1/p' <<<"$line")
    damped=$(sed -nE 's/.*first damped frame at tick ([0-9]+).*/\1/p' <<<"$line")
    ool=$(sed -nE 's/.*out-of-limit frames ([0-9]+) of ([0-9]+).*/\1 of \2/p' <<<"$line")
    if [ -n "$safe_tick" ]; then
      react="$safe_tick (+$((safe_tick - fault_tick)))"
    else
      react="never"; cause="-"
    fi
    [ -n "$damped" ] && damped_s="$damped (+$((damped - fault_tick)))" || damped_s="none"
    printf '| `%s` | %s | %s | %s | %s | %s | %s |\n' "$f" "$at" "$phase" "$react" "$cause" "$damped_s" "$ool"
    case "$ool" in 0\ of*) ;; *) bad=1 ;; esac
    if [[ " $TOLERATED " == *" $f "* ]]; then
      [ -z "$safe_tick" ] || bad=1
    else
      [ -n "$damped" ] || bad=1
    fi
  done
done
exit $bad
